#include "pipeline/evaluation.hpp"

#include "base/classes.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace semap::pipeline {

SemanticEvaluation::SemanticEvaluation(std::size_t every, std::uint32_t classes, std::size_t until)
    : every_(every), until_(until), metrics_(classes), covered_(classes) {}

semantic::SemanticSummary SemanticEvaluation::with_coverage(semantic::SemanticSummary all,
                                                            const semantic::SemanticSummary& covered) {
  all.coverage = all.pixels ? double(covered.pixels) / double(all.pixels) : 0.0;
  return all;
}

bool SemanticEvaluation::wants(const io::Frame& frame) const {
  return every_ != 0 && !frame.labels.empty() && (frame.index + 1) % every_ == 0 && (until_ == 0 || frame.index < until_);
}

bool SemanticEvaluation::add(Pipeline& pipeline, const io::Frame& frame, const FrameReport& report) {
  if (!wants(frame)) return false;
  add(pipeline.frame_view(report.pose), frame);
  return true;
}

void SemanticEvaluation::add(const semantic::ClassView& view, const io::Frame& frame) {
  const cv::Mat truth = frame.labels.isContinuous() ? frame.labels : frame.labels.clone();
  if (view.classes.size() != truth.total())
    throw std::invalid_argument("evaluation: frame '" + frame.name + "' has labels of another size than the map's view");
  const std::span<const std::uint8_t> gt(truth.data, truth.total());
  metrics_.add(std::span<const std::uint8_t>(view.classes), gt);
  // The map's own pixels: ground truth elsewhere set to 0, which the metrics ignore.
  std::vector<std::uint8_t> on_map(gt.begin(), gt.end());
  for (std::size_t i = 0; i < on_map.size(); ++i)
    if (view.source[i] != semantic::ClassSource::map) on_map[i] = 0;
  covered_.add(std::span<const std::uint8_t>(view.classes), std::span<const std::uint8_t>(on_map));
}

std::string semantic_table(const semantic::SemanticSummary& s, const std::optional<semantic::SemanticSummary>& covered) {
  const auto pct = [](double v) {
    char b[16];
    if (std::isnan(v)) return std::string("     -");
    std::snprintf(b, sizeof b, "%6.1f", 100.0 * v);
    return std::string(b);
  };
  const auto acc = [](const semantic::SemanticSummary& x, std::size_t c) {
    return c < x.per_class_acc.size() ? x.per_class_acc[c] : NAN;
  };
  std::ostringstream out;
  out << "class          accuracy %   IoU %" << (covered ? "   on map pixels %" : "") << "\n";
  for (std::size_t c = 1; c < s.per_class_acc.size(); ++c) {
    if (std::isnan(s.per_class_acc[c])) continue;  // not in the ground truth
    const std::string name = c < class_names.size() ? std::string(class_names[c]) : "class " + std::to_string(c);
    out << name << std::string(name.size() < 15 ? 15 - name.size() : 1, ' ') << "    " << pct(s.per_class_acc[c])
        << "  " << pct(c < s.per_class_iou.size() ? s.per_class_iou[c] : NAN);
    if (covered) out << "   " << pct(acc(*covered, c));
    out << "\n";
  }
  const auto row = [&](const char* name, double all, double on_map) {
    out << name << pct(all);
    if (covered) out << "           " << pct(on_map);
    out << "\n";
  };
  row("class average      ", s.class_acc, covered ? covered->class_acc : NAN);
  row("pixel average      ", s.pixel_acc, covered ? covered->pixel_acc : NAN);
  row("mean IoU           ", s.miou, covered ? covered->miou : NAN);
  out << "coverage           " << pct(s.coverage) << "   (pixels the map labelled; the others show the frame's network class)\n"
      << "(" << s.frames << " frames, " << s.pixels << " labelled pixels)\n";
  return out.str();
}

}  // namespace semap::pipeline
