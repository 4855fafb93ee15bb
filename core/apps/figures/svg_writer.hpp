#pragma once
// A minimal SVG writer for the analysis figures: groups, lines, polylines,
// text, and 2-D plot panels (data → pixel mapping, axes with ticks and unit
// labels, legend). Output is well-formed XML (text is escaped).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace stiffrt::core::cli {

struct SvgStyle {
  std::string stroke = "black";
  double width = 1.5;
  std::string fill = "none";
  std::string dash;        // e.g. "6,4"; empty: solid
  double fill_opacity = 1.0;
};

struct SvgRect {
  double x, y, w, h;  // pixels, y down
};

class SvgWriter {
 public:
  SvgWriter(double width_px, double height_px);
  void open_group(const std::string& id, const std::string& css_class = "");
  void close_group();
  void line(Eigen::Vector2d a, Eigen::Vector2d b, const SvgStyle& s);
  void polyline(const std::vector<Eigen::Vector2d>& px, const SvgStyle& s, bool closed);
  void circle(Eigen::Vector2d c, double r_px, const SvgStyle& s);
  // A rectangle (pixels); css_class names it for tests and CSS (e.g. heat-map cells).
  void rect(const SvgRect& r, const SvgStyle& s, const std::string& css_class = "");
  // anchor: "start", "middle", "end"
  void text(Eigen::Vector2d p, const std::string& t, double size_px = 12, const std::string& anchor = "start",
            double rotate_deg = 0.0);
  std::string str() const;  // closes any open group
  // common::write_output_file: a temporary renamed over path when complete;
  // throws common::OutputError (exit 3) naming the file when it cannot be written.
  void save(const std::string& path) const;

 private:
  std::string body_;
  int open_groups_ = 0;
  double w_, h_;
};

// One plot: data bounds mapped into a pixel box (y up in data).
class SvgPanel {
 public:
  // equal_aspect: the same scale on both axes (regions, arms); the bounds are
  // widened to fit the box.
  SvgPanel(SvgRect box, Eigen::Vector2d lo, Eigen::Vector2d hi, bool equal_aspect);
  Eigen::Vector2d px(Eigen::Vector2d data) const;
  void axes(SvgWriter& w, const std::string& title, const std::string& xlabel, const std::string& ylabel) const;
  void curve(SvgWriter& w, const std::vector<Eigen::Vector2d>& data, const SvgStyle& s, bool closed) const;
  void arrow(SvgWriter& w, Eigen::Vector2d from, Eigen::Vector2d to, const SvgStyle& s) const;
  void hline(SvgWriter& w, double y, const SvgStyle& s) const;
  void vline(SvgWriter& w, double x, const SvgStyle& s) const;
  struct LegendEntry {
    std::string label;
    SvgStyle style;
  };
  void legend(SvgWriter& w, const std::vector<LegendEntry>& entries) const;
  // The same legend in the corner of the box that hides the least of the
  // closed curves in `data` (a segment is one curve of two points; ties:
  // top left, top right, bottom left, bottom right).
  void legend(SvgWriter& w, const std::vector<LegendEntry>& entries,
              const std::vector<std::vector<Eigen::Vector2d>>& data) const;

 private:
  SvgRect box_;
  Eigen::Vector2d lo_, hi_;
};

// Bounds of a set of point sets, padded by `pad` (fraction of the span).
void bounds_of(const std::vector<std::vector<Eigen::Vector2d>>& sets, double pad, Eigen::Vector2d& lo,
               Eigen::Vector2d& hi);

}  // namespace stiffrt::core::cli
