#include "pipeline/evaluation.hpp"

#include "base/classes.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace semap::pipeline {

SemanticEvaluation::SemanticEvaluation(std::size_t every, std::uint32_t classes) : every_(every), metrics_(classes) {}

bool SemanticEvaluation::add(Pipeline& pipeline, const io::Frame& frame, const FrameReport& report) {
  if (every_ == 0 || frame.labels.empty() || (frame.index + 1) % every_ != 0) return false;
  const cv::Mat truth = frame.labels.isContinuous() ? frame.labels : frame.labels.clone();
  const auto classes = pipeline.class_map(report.pose);
  if (classes.size() != truth.total())
    throw std::invalid_argument("evaluation: frame '" + frame.name + "' has labels of another size than the map's view");
  metrics_.add(std::span<const std::uint8_t>(classes), {truth.data, truth.total()});
  return true;
}

std::string semantic_table(const semantic::SemanticSummary& s) {
  const auto pct = [](double v) {
    char b[16];
    if (std::isnan(v)) return std::string("     -");
    std::snprintf(b, sizeof b, "%6.1f", 100.0 * v);
    return std::string(b);
  };
  std::ostringstream out;
  out << "class          accuracy %   IoU %\n";
  for (std::size_t c = 1; c < s.per_class_acc.size(); ++c) {
    if (std::isnan(s.per_class_acc[c])) continue;  // not in the ground truth
    const std::string name = c < class_names.size() ? std::string(class_names[c]) : "class " + std::to_string(c);
    out << name << std::string(name.size() < 15 ? 15 - name.size() : 1, ' ') << "    " << pct(s.per_class_acc[c])
        << "  " << pct(c < s.per_class_iou.size() ? s.per_class_iou[c] : NAN) << "\n";
  }
  out << "class average      " << pct(s.class_acc) << "\n"
      << "pixel average      " << pct(s.pixel_acc) << "\n"
      << "mean IoU           " << pct(s.miou) << "\n"
      << "coverage           " << pct(s.coverage) << "\n"
      << "(" << s.frames << " frames, " << s.pixels << " labelled pixels)\n";
  return out.str();
}

}  // namespace semap::pipeline
