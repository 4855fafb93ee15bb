// Figures of the analysis subcommands.
#include "figures/svg_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "figures/svg_writer.hpp"

namespace stiffrt::core::cli {
namespace {

constexpr double kMm = 1000.0;  // displacement plots are in mm
const char* kColours[] = {"#1f4fd1", "#d12f1f", "#1a9a3a", "#8a2be2", "#cc7a00", "#555555", "#008b8b", "#b8860b"};

std::vector<Eigen::Vector2d> scaled(const std::vector<Eigen::Vector2d>& v, double k) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : v) out.push_back(k * p);
  return out;
}

Eigen::Vector2d dir2(const TaskVector& d, const std::array<int, 2>& ax) { return {d[ax[0]], d[ax[1]]}; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void draw_arm(SvgWriter& w, const SvgPanel& p, const std::vector<Eigen::Vector2d>& pts, const std::string& id,
              const SvgStyle& s) {
  w.open_group(id, "arm");
  p.curve(w, pts, s, false);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) w.circle(p.px(pts[i]), 4, SvgStyle{s.stroke, 1.2, "white", "", 1});
  w.circle(p.px(pts.back()), 3, SvgStyle{s.stroke, 1.2, s.stroke, "", 1});
  w.close_group();
}

// One curve in its own named group (ids and classes let tests and CSS find it).
void group_curve(SvgWriter& w, const SvgPanel& p, const std::string& id, const std::string& css_class,
                 const std::vector<Eigen::Vector2d>& data, const SvgStyle& s, bool closed) {
  w.open_group(id, css_class);
  p.curve(w, data, s, closed);
  w.close_group();
}

// The figure title, shrunk from 15 px so that it fits the canvas (a 7-joint
// configuration in degrees is long): about 0.6 em per character, counted in
// code points (titles may hold UTF-8 such as σ).
void title_text(SvgWriter& w, double canvas_width_px, const std::string& title) {
  std::size_t chars = 0;
  for (unsigned char c : title) chars += (c & 0xC0) != 0x80;
  const double fit = (canvas_width_px - 40.0) / (0.6 * static_cast<double>(std::max<std::size_t>(chars, 1)));
  w.text({20, 24}, title, std::clamp(fit, 9.0, 15.0));
}
}  // namespace

std::vector<Eigen::Vector2d> planar_arm_points(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  std::vector<Eigen::Vector2d> pts;
  const Eigen::Vector3d base = model.X_W_base.translation();
  pts.emplace_back(base.x(), base.y());
  for (int k = 1; k < model.dof(); ++k) pts.emplace_back(ws.p_W_joint[k].x(), ws.p_W_joint[k].y());
  const Eigen::Vector3d t = ws.X_W_tool.translation();
  pts.emplace_back(t.x(), t.y());
  return pts;
}

void write_region_svg(const std::string& path, const std::string& title, const RobotModel& model,
                      const JointVector& q0, const TaskVector& direction, const std::vector<PlaneSection>& sections) {
  const bool planar = model.task == TaskSpace::kPlanarXY;
  const int rows = static_cast<int>(sections.size());
  const int cols = planar ? 3 : 2;
  const double pw = 330, ph = 300, mx = 80, my = 60;
  const double width = cols * (pw + mx) + 20;
  SvgWriter w(width, rows * (ph + my + 20) + 40);
  title_text(w, width, title);
  const SvgStyle sfr{"#1f4fd1", 2.0, "none", "", 1}, sfp{"#d12f1f", 1.5, "none", "6,4", 1},
      sfe{"black", 1.5, "none", "2,3", 1}, arrow{"#1a9a3a", 2.0, "none", "", 1};
  for (int r = 0; r < rows; ++r) {
    const PlaneSection& s = sections[r];
    const std::string xa = axis_name(model.task, s.axes[0]), ya = axis_name(model.task, s.axes[1]);
    const std::string plane = xa + ya;
    const double top = 60 + r * (ph + my + 20);
    int c = 0;
    if (planar) {
      const auto pts = planar_arm_points(model, q0);
      Eigen::Vector2d lo, hi;
      bounds_of({pts}, 0.25, lo, hi);
      SvgPanel p({mx + c * (pw + mx), top, pw, ph}, lo, hi, true);
      w.open_group("arm-panel", "panel");
      p.axes(w, "arm at q0", "x [m]", "y [m]");
      draw_arm(w, p, pts, "arm-q0", SvgStyle{"#333", 3.0, "none", "", 1});
      const double L = 0.25 * (hi - lo).norm();
      p.arrow(w, pts.back(), pts.back() + L * dir2(direction, s.axes), arrow);
      w.close_group();
      ++c;
    }
    {
      const auto a = scaled(s.sfr_m, kMm), b = scaled(s.sfp_m, kMm), e = scaled(s.sfe_m, kMm);
      Eigen::Vector2d lo, hi;
      bounds_of({a, b, e}, 0.08, lo, hi);
      SvgPanel p({mx + c * (pw + mx), top, pw, ph}, lo, hi, true);
      w.open_group("displacement-" + plane, "panel");
      p.axes(w, planar ? "displacement regions" : "displacement, " + plane + " section",
             "δ" + xa + " [mm]", "δ" + ya + " [mm]");
      group_curve(w, p, "sfr-" + plane, "sfr", a, sfr, true);
      group_curve(w, p, "sfp-" + plane, "sfp", b, sfp, true);
      group_curve(w, p, "sfe-" + plane, "sfe", e, sfe, true);
      const double L = 0.45 * std::min(hi.x() - lo.x(), hi.y() - lo.y());
      if (dir2(direction, s.axes).norm() > 1e-9)
        p.arrow(w, {0, 0}, L * dir2(direction, s.axes).normalized(), arrow);
      p.legend(w, {{"SFR (eq. 3 march)", sfr}, {"SFP (linearised)", sfp}, {"SFE (eq. 5)", sfe},
                   {"disturbance direction", arrow}},
               {a, b, e, {Eigen::Vector2d::Zero(), L * dir2(direction, s.axes).normalized()}});
      w.close_group();
      ++c;
    }
    {
      const auto& a = s.sfr_force_N;
      Eigen::Vector2d lo, hi;
      bounds_of({a, s.force_polytope_N, s.force_ellipse_N}, 0.08, lo, hi);
      SvgPanel p({mx + c * (pw + mx), top, pw, ph}, lo, hi, true);
      w.open_group("force-" + plane, "panel");
      const bool rot = model.task == TaskSpace::kPose6D && s.axes[1] >= 3;
      p.axes(w, planar ? "force regions" : "force, " + plane + " section", "f" + xa + " [N]",
             "f" + ya + (rot ? " [N m]" : " [N]"));
      group_curve(w, p, "sfr-force-" + plane, "sfr-force", a, sfr, true);
      group_curve(w, p, "force-polytope-" + plane, "force-polytope", s.force_polytope_N, sfp, true);
      group_curve(w, p, "force-ellipsoid-" + plane, "force-ellipsoid", s.force_ellipse_N, sfe, true);
      p.legend(w, {{"Kc·SFR (reachable force)", sfr}, {"force polytope", sfp}, {"force ellipsoid (eq. 4)", sfe}},
               {a, s.force_polytope_N, s.force_ellipse_N});
      w.close_group();
    }
  }
  w.save(path);
}

void write_optimize_svg(const std::string& path, const std::string& title, const RobotModel& model,
                        const JointVector& q_initial, const JointVector& q_final, const TaskVector& direction,
                        const std::vector<PlaneSection>& initial, const std::vector<PlaneSection>& final_sections) {
  const bool planar = model.task == TaskSpace::kPlanarXY;
  const int rows = static_cast<int>(initial.size());
  const double pw = 360, ph = 320, mx = 90, my = 60;
  // A spatial arm is not drawn: its rows hold the region panel only.
  const double width = (planar ? 2 : 1) * (pw + mx) + (planar ? 20 : 160);
  const double region_x = planar ? 2 * mx + pw : mx;
  SvgWriter w(width, rows * (ph + my + 20) + 40);
  title_text(w, width, title);
  const SvgStyle init_s{"#1f4fd1", 1.8, "none", "6,4", 1}, fin_s{"black", 2.2, "none", "", 1},
      init_e{"#1f4fd1", 1.2, "none", "2,3", 1}, fin_e{"#d12f1f", 1.4, "none", "2,3", 1},
      arrow{"#1a9a3a", 2.0, "none", "", 1};
  for (int r = 0; r < rows; ++r) {
    const auto& si = initial[r];
    const auto& sf = final_sections[r];
    const std::string xa = axis_name(model.task, si.axes[0]), ya = axis_name(model.task, si.axes[1]);
    const std::string plane = xa + ya;
    const double top = 60 + r * (ph + my + 20);
    if (planar) {
      const auto a = planar_arm_points(model, q_initial), b = planar_arm_points(model, q_final);
      Eigen::Vector2d lo, hi;
      bounds_of({a, b}, 0.2, lo, hi);
      SvgPanel p({mx, top, pw, ph}, lo, hi, true);
      w.open_group("arm-panel", "panel");
      p.axes(w, "arms: initial (dashed) and optimised (solid)", "x [m]", "y [m]");
      draw_arm(w, p, a, "arm-initial", init_s);
      draw_arm(w, p, b, "arm-final", fin_s);
      const double L = 0.12 * (hi - lo).norm();
      p.arrow(w, a.back(), a.back() + L * dir2(direction, si.axes), arrow);
      p.legend(w, {{"initial", init_s}, {"optimised", fin_s}, {"disturbance", arrow}});
      w.close_group();
    }
    const auto ai = scaled(si.sfr_m, kMm), af = scaled(sf.sfr_m, kMm);
    const auto ei = scaled(si.sfe_m, kMm), ef = scaled(sf.sfe_m, kMm);
    Eigen::Vector2d lo, hi;
    bounds_of({ai, af, ei, ef}, 0.08, lo, hi);
    SvgPanel p({region_x, top, pw, ph}, lo, hi, true);
    w.open_group("regions-" + plane, "panel");
    p.axes(w, planar ? "SFR and SFE before / after" : "SFR and SFE, displacements in " + plane, "δ" + xa + " [mm]",
           "δ" + ya + " [mm]");
    group_curve(w, p, "sfr-initial-" + plane, "sfr-initial", ai, init_s, true);
    group_curve(w, p, "sfr-final-" + plane, "sfr-final", af, fin_s, true);
    group_curve(w, p, "sfe-initial-" + plane, "sfe-initial", ei, init_e, true);
    group_curve(w, p, "sfe-final-" + plane, "sfe-final", ef, fin_e, true);
    const double L = 0.45 * std::min(hi.x() - lo.x(), hi.y() - lo.y());
    if (dir2(direction, si.axes).norm() > 1e-9) p.arrow(w, {0, 0}, L * dir2(direction, si.axes).normalized(), arrow);
    p.legend(w, {{"SFR initial", init_s}, {"SFR optimised", fin_s}, {"SFE initial", init_e},
                 {"SFE optimised", fin_e}, {"disturbance", arrow}},
             {ai, af, ei, ef, {Eigen::Vector2d::Zero(), L * dir2(direction, si.axes).normalized()}});
    w.close_group();
  }
  w.save(path);
}

void write_sweep_svg(const std::string& path, const std::string& title, const RobotModel& model,
                     const TaskMatrix& Kc, const TaskVector& direction, const std::vector<SweepCurve>& curves) {
  const double pw = 620, ph = 250, mx = 80;
  const double width = pw + 2 * mx + 120;
  SvgWriter w(width, 2 * ph + 200);
  title_text(w, width, title);
  double s_max = 0;
  for (const auto& c : curves) s_max = std::max(s_max, c.ray.extent_m);
  s_max *= 1.15;
  const TaskVector fdir = Kc * direction;  // f = Kc δx = s Kc d along the ray
  // Force panel: the stiffness law is the same for every pose; the poses differ
  // in where it stops being realisable (their saturation points).
  std::vector<Eigen::Vector2d> fnorm = {{0, 0}, {s_max * kMm, s_max * fdir.norm()}};
  SvgPanel pf({mx, 60, pw, ph}, {0, 0}, {s_max * kMm, 1.1 * s_max * fdir.norm()}, false);
  w.open_group("force-panel", "panel");
  pf.axes(w, "end-point force vs displacement", "displacement s along the direction [mm]", "|f| [N]");
  const SvgStyle law{"#444", 2.0, "none", "", 1};
  pf.curve(w, fnorm, law, false);
  std::vector<SvgPanel::LegendEntry> leg = {{"|f| = |Kc d| s (desired)", law}};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const SvgStyle st{kColours[i % 8], 1.5, "none", "5,3", 1};
    const double s = curves[i].ray.extent_m;
    w.open_group("saturation-" + curves[i].name, "saturation");
    pf.vline(w, s * kMm, st);
    w.circle(pf.px({s * kMm, s * fdir.norm()}), 4, SvgStyle{st.stroke, 1.5, st.stroke, "", 1});
    w.close_group();
    leg.push_back({curves[i].name + ": saturates at " + fmt("%.2f", s * kMm) + " mm (joint " +
                       std::to_string(curves[i].ray.saturating_joint + 1) + ")",
                   st});
  }
  pf.legend(w, leg);
  w.close_group();

  double tmax = 0;
  for (int i = 0; i < model.dof(); ++i) tmax = std::max(tmax, model.joints[i].limits.torque_max_Nm);
  SvgPanel pt({mx, 60 + ph + 80, pw, ph}, {0, -1.15 * tmax}, {s_max * kMm, 1.15 * tmax}, false);
  w.open_group("torque-panel", "panel");
  pt.axes(w, "joint torques vs displacement (eq. 3)", "displacement s along the direction [mm]", "τ [N m]");
  std::vector<SvgPanel::LegendEntry> tleg;
  const char* kDash[] = {"", "6,3", "2,2", "8,2,2,2"};
  for (int j = 0; j < model.dof(); ++j) {
    const SvgStyle lim{"#999", 1.0, "none", kDash[j % 4], 1};
    pt.hline(w, model.joints[j].limits.torque_max_Nm, lim);
    pt.hline(w, -model.joints[j].limits.torque_max_Nm, lim);
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (int j = 0; j < model.dof(); ++j) {
      std::vector<Eigen::Vector2d> pts;
      pts.emplace_back(0.0, 0.0);  // f0 = 0: τ0 = 0
      for (const auto& tp : curves[i].ray.trace) pts.emplace_back(tp.s_m * kMm, tp.tau_Nm[j]);
      if (curves[i].ray.saturating_joint >= 0)
        pts.emplace_back(curves[i].ray.extent_m * kMm, curves[i].ray.tau_end_Nm[j]);
      const SvgStyle st{kColours[i % 8], 1.8, "none", kDash[j % 4], 1};
      group_curve(w, pt, "torque-" + curves[i].name + "-joint" + std::to_string(j + 1), "torque", pts, st, false);
      tleg.push_back({curves[i].name + ": τ" + std::to_string(j + 1), st});
    }
  }
  tleg.push_back({"±τlim (grey)", SvgStyle{"#999", 1.0, "none", "", 1}});
  pt.legend(w, tleg);
  w.close_group();
  w.save(path);
}

}  // namespace stiffrt::core::cli
