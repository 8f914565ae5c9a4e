#pragma once
// A minimal SVG writer: just the shapes the evaluation plots draw.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cfear::eval {

class SvgDocument {
 public:
  SvgDocument(double width, double height);

  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width,
            const std::string& dash = "");
  void polyline(const std::vector<Eigen::Vector2d>& points, const std::string& stroke, double width,
                const std::string& dash = "");
  void circle(double x, double y, double r, const std::string& fill, const std::string& stroke = "none");
  void rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke = "none");
  enum class Anchor { Start, Middle, End };
  void text(double x, double y, const std::string& content, double size, Anchor anchor = Anchor::Start,
            const std::string& fill = "#222", double rotate_deg = 0.0, bool bold = false);

  std::string str() const;
  // Throws std::runtime_error naming the file when it cannot be written.
  void save(const std::filesystem::path& file) const;

 private:
  double width_;
  double height_;
  std::string body_;
};

}  // namespace cfear::eval
