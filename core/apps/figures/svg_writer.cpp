// SVG output for the analysis figures.
#include "figures/svg_writer.hpp"

#include "stiffrt/common/output_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace stiffrt::core::cli {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string style_attrs(const SvgStyle& s) {
  std::string a = " stroke=\"" + escape(s.stroke) + "\" stroke-width=\"" + num(s.width) + "\" fill=\"" + escape(s.fill) + "\"";
  if (s.fill != "none" && s.fill_opacity < 1.0) a += " fill-opacity=\"" + num(s.fill_opacity) + "\"";
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + escape(s.dash) + "\"";
  return a;
}

// "Nice" tick step (1, 2, 5 × 10^k) for about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * mag >= raw) return f * mag;
  }
  return 10.0 * mag;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

SvgWriter::SvgWriter(double width_px, double height_px) : w_(width_px), h_(height_px) {}

void SvgWriter::open_group(const std::string& id, const std::string& css_class) {
  body_ += "<g id=\"" + escape(id) + "\"" + (css_class.empty() ? "" : " class=\"" + escape(css_class) + "\"") + ">\n";
  ++open_groups_;
}

void SvgWriter::close_group() {
  if (open_groups_ == 0) return;
  body_ += "</g>\n";
  --open_groups_;
}

void SvgWriter::line(Eigen::Vector2d a, Eigen::Vector2d b, const SvgStyle& s) {
  body_ += "<line x1=\"" + num(a.x()) + "\" y1=\"" + num(a.y()) + "\" x2=\"" + num(b.x()) + "\" y2=\"" + num(b.y()) +
           "\"" + style_attrs(s) + "/>\n";
}

void SvgWriter::polyline(const std::vector<Eigen::Vector2d>& px, const SvgStyle& s, bool closed) {
  if (px.empty()) return;
  std::string pts;
  for (const auto& p : px) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    pts += num(p.x()) + "," + num(p.y()) + " ";
  }
  body_ += std::string(closed ? "<polygon" : "<polyline") + " points=\"" + pts + "\"" + style_attrs(s) + "/>\n";
}

void SvgWriter::circle(Eigen::Vector2d c, double r_px, const SvgStyle& s) {
  body_ += "<circle cx=\"" + num(c.x()) + "\" cy=\"" + num(c.y()) + "\" r=\"" + num(r_px) + "\"" + style_attrs(s) + "/>\n";
}

void SvgWriter::rect(const SvgRect& r, const SvgStyle& s, const std::string& css_class) {
  std::ostringstream os;  // a stream, not chained + (GCC 12's false -Wrestrict)
  os << "<rect x=\"" << num(r.x) << "\" y=\"" << num(r.y) << "\" width=\"" << num(r.w) << "\" height=\"" << num(r.h) << "\"";
  if (!css_class.empty()) os << " class=\"" << escape(css_class) << "\"";
  // A filled cell without an outline: the fill alone (heat maps hold thousands).
  os << (s.stroke == "none" ? " fill=\"" + escape(s.fill) + "\"" : style_attrs(s)) << "/>\n";
  body_ += os.str();
}

void SvgWriter::text(Eigen::Vector2d p, const std::string& t, double size_px, const std::string& anchor,
                     double rotate_deg) {
  // Built with a stream: GCC 12 warns falsely (-Wrestrict) on chained string +.
  std::ostringstream os;
  os << "<text x=\"" << num(p.x()) << "\" y=\"" << num(p.y()) << "\" font-size=\"" << num(size_px)
     << "\" font-family=\"sans-serif\" text-anchor=\"" << anchor << "\"";
  if (rotate_deg != 0.0) os << " transform=\"rotate(" << num(rotate_deg) << " " << num(p.x()) << " " << num(p.y()) << ")\"";
  os << ">" << escape(t) << "</text>\n";
  body_ += os.str();
}

std::string SvgWriter::str() const {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    num(w_) + "\" height=\"" + num(h_) + "\" viewBox=\"0 0 " + num(w_) + " " + num(h_) + "\">\n" +
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" + body_;
  for (int i = 0; i < open_groups_; ++i) out += "</g>\n";
  return out + "</svg>\n";
}

void SvgWriter::save(const std::string& path) const {
  common::write_output_file(path, str(), "--svg");  // temporary + rename; OutputError (exit 3) naming the path
}

SvgPanel::SvgPanel(SvgRect box, Eigen::Vector2d lo, Eigen::Vector2d hi, bool equal_aspect)
    : box_(box), lo_(lo), hi_(hi) {
  for (int i = 0; i < 2; ++i) {
    if (!(hi_[i] > lo_[i])) {
      lo_[i] -= 1.0;
      hi_[i] += 1.0;
    }
  }
  if (equal_aspect) {
    const double sx = box_.w / (hi_.x() - lo_.x());
    const double sy = box_.h / (hi_.y() - lo_.y());
    const double s = std::min(sx, sy);
    const Eigen::Vector2d c = 0.5 * (lo_ + hi_);
    const Eigen::Vector2d half(0.5 * box_.w / s, 0.5 * box_.h / s);
    lo_ = c - half;
    hi_ = c + half;
  }
}

Eigen::Vector2d SvgPanel::px(Eigen::Vector2d d) const {
  return {box_.x + (d.x() - lo_.x()) / (hi_.x() - lo_.x()) * box_.w,
          box_.y + box_.h - (d.y() - lo_.y()) / (hi_.y() - lo_.y()) * box_.h};
}

void SvgPanel::axes(SvgWriter& w, const std::string& title, const std::string& xlabel,
                    const std::string& ylabel) const {
  const SvgStyle frame{"#444", 1.0, "none", "", 1.0};
  const SvgStyle grid{"#ddd", 0.6, "none", "", 1.0};
  w.open_group("axes", "axes");
  const double sx = tick_step(hi_.x() - lo_.x(), 6);
  for (double t = std::ceil(lo_.x() / sx) * sx; t <= hi_.x() + 1e-12; t += sx) {
    const Eigen::Vector2d a = px({t, lo_.y()});
    w.line(a, px({t, hi_.y()}), grid);
    w.text(a + Eigen::Vector2d(0, 14), tick_label(t, sx), 10, "middle");
  }
  const double sy = tick_step(hi_.y() - lo_.y(), 6);
  for (double t = std::ceil(lo_.y() / sy) * sy; t <= hi_.y() + 1e-12; t += sy) {
    const Eigen::Vector2d a = px({lo_.x(), t});
    w.line(a, px({hi_.x(), t}), grid);
    w.text(a + Eigen::Vector2d(-4, 4), tick_label(t, sy), 10, "end");
  }
  if (lo_.x() < 0 && hi_.x() > 0) w.line(px({0, lo_.y()}), px({0, hi_.y()}), SvgStyle{"#999", 0.8, "none", "", 1.0});
  if (lo_.y() < 0 && hi_.y() > 0) w.line(px({lo_.x(), 0}), px({hi_.x(), 0}), SvgStyle{"#999", 0.8, "none", "", 1.0});
  w.polyline({{box_.x, box_.y}, {box_.x + box_.w, box_.y}, {box_.x + box_.w, box_.y + box_.h}, {box_.x, box_.y + box_.h}},
             frame, true);
  w.text({box_.x + box_.w / 2, box_.y - 8}, title, 13, "middle");
  w.text({box_.x + box_.w / 2, box_.y + box_.h + 32}, xlabel, 12, "middle");
  w.text({box_.x - 46, box_.y + box_.h / 2}, ylabel, 12, "middle", -90);
  w.close_group();
}

void SvgPanel::curve(SvgWriter& w, const std::vector<Eigen::Vector2d>& data, const SvgStyle& s, bool closed) const {
  std::vector<Eigen::Vector2d> p;
  p.reserve(data.size());
  for (const auto& d : data) p.push_back(px(d));
  w.polyline(p, s, closed);
}

void SvgPanel::arrow(SvgWriter& w, Eigen::Vector2d from, Eigen::Vector2d to, const SvgStyle& s) const {
  const Eigen::Vector2d a = px(from), b = px(to);
  w.line(a, b, s);
  const Eigen::Vector2d u = (b - a).normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  SvgStyle head = s;
  head.fill = s.stroke;
  head.dash.clear();
  w.polyline({b, b - 10 * u + 4 * n, b - 10 * u - 4 * n}, head, true);
}

void SvgPanel::hline(SvgWriter& w, double y, const SvgStyle& s) const { w.line(px({lo_.x(), y}), px({hi_.x(), y}), s); }
void SvgPanel::vline(SvgWriter& w, double x, const SvgStyle& s) const { w.line(px({x, lo_.y()}), px({x, hi_.y()}), s); }

namespace {
// Legend box geometry in pixels: width of the text column and the frame.
double legend_text_width(const std::vector<SvgPanel::LegendEntry>& entries) {
  double width = 0;
  for (const auto& e : entries) width = std::max(width, 6.5 * static_cast<double>(e.label.size()));
  return width;
}
}  // namespace

void SvgPanel::legend(SvgWriter& w, const std::vector<LegendEntry>& entries) const {
  legend(w, entries, {});
}

void SvgPanel::legend(SvgWriter& w, const std::vector<LegendEntry>& entries,
                      const std::vector<std::vector<Eigen::Vector2d>>& data) const {
  const double width = legend_text_width(entries);
  const double frame_w = width + 40, frame_h = 16.0 * static_cast<double>(entries.size()) + 3;
  // Candidate frames' top-left corners (pixels), 4 px inside the box.
  const std::array<Eigen::Vector2d, 4> corners{
      Eigen::Vector2d{box_.x + 4, box_.y + 3}, Eigen::Vector2d{box_.x + box_.w - 4 - frame_w, box_.y + 3},
      Eigen::Vector2d{box_.x + 4, box_.y + box_.h - 3 - frame_h},
      Eigen::Vector2d{box_.x + box_.w - 4 - frame_w, box_.y + box_.h - 3 - frame_h}};
  // Score of a corner: the fraction of each curve the frame would hide,
  // summed over the curves, so that a short arrow weighs as much as a
  // 720-point region boundary. Each set is a closed curve, sampled along its
  // segments so that a long edge crossing the corner counts, not only its ends.
  std::size_t best = 0;
  double best_hidden = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < corners.size(); ++c) {
    double hidden = 0;
    for (const auto& set : data) {
      std::size_t inside = 0, samples = 0;
      for (std::size_t i = 0; i < set.size(); ++i) {
        const Eigen::Vector2d& a = set[i];
        const Eigen::Vector2d& b = set[(i + 1) % set.size()];
        if (!a.allFinite() || !b.allFinite()) continue;
        for (int k = 0; k < 16; ++k, ++samples) {
          const Eigen::Vector2d q = px(a + (b - a) * (k / 16.0)) - corners[c];
          if (q.x() >= 0 && q.x() <= frame_w && q.y() >= 0 && q.y() <= frame_h) ++inside;
        }
      }
      if (samples > 0) hidden += static_cast<double>(inside) / static_cast<double>(samples);
    }
    if (hidden < best_hidden) {
      best_hidden = hidden;
      best = c;
    }
  }
  w.open_group("legend", "legend");
  const double x = corners[best].x() + 4, y0 = corners[best].y() + 11;
  w.polyline({{x - 4, y0 - 11}, {x + 36 + width, y0 - 11}, {x + 36 + width, y0 + 16.0 * entries.size() - 8},
              {x - 4, y0 + 16.0 * entries.size() - 8}},
             SvgStyle{"#888", 0.6, "white", "", 0.85}, true);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = y0 + 16.0 * i;
    w.line({x, y - 4}, {x + 26, y - 4}, entries[i].style);
    w.text({x + 32, y}, entries[i].label, 11);
  }
  w.close_group();
}

void bounds_of(const std::vector<std::vector<Eigen::Vector2d>>& sets, double pad, Eigen::Vector2d& lo,
               Eigen::Vector2d& hi) {
  lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& s : sets)
    for (const auto& p : s) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  if (!std::isfinite(lo.x())) {
    lo.setConstant(-1);
    hi.setConstant(1);
  }
  const Eigen::Vector2d span = (hi - lo).cwiseMax(1e-12);
  lo -= pad * span;
  hi += pad * span;
}

}  // namespace stiffrt::core::cli
