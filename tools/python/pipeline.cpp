// semap.Pipeline: the per-frame flow of pipeline::Pipeline driven from Python through
// pipeline::Runner in push mode, so that a Python run keeps the same books as `semap run`
// (trajectory, evaluation against labels, warnings, statistics) and save() writes the same
// results folder. The GIL is released while the engine works; one lock per object serialises
// calls from several Python threads.
#include "binding.hpp"
#include "frames.hpp"

#include "export/stats_json.hpp"
#include "gpu/context.hpp"
#include "options/environment.hpp"
#include "options/run_options.hpp"
#include "pipeline/results.hpp"

#include <pybind11/stl.h>

#include <cstddef>
#include <mutex>

namespace semap::python {
namespace {

static_assert(sizeof(slam::Surfel) == 64, "the map arrays below are strided views of 64-byte surfels");

struct FrameResult {
  std::size_t frame = 0;
  double timestamp = 0;
  py::object pose, class_map, label_map;
  bool tracked = false, fused = false;
  std::string tracking_failure;
  py::dict stages_ms;
  double wall_ms = 0;
};

// int32 view of uint32 labels (LabelTable::kNone, 0xFFFFFFFF, reads as -1 as in the PLY files).
py::array labels_view(std::vector<std::uint32_t>&& labels, std::vector<py::ssize_t> shape) {
  return take_vector(std::move(labels), std::move(shape)).attr("view")(py::dtype::of<std::int32_t>());
}

pipeline::RunnerConfig runner_config(const py::object& config) {
  cli::Args args("semap.Pipeline", "", {}, "");
  if (py::isinstance<py::dict>(config)) {
    std::vector<cli::ConfigEntry> entries;
    for (const auto& [k, v] : config.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw py::type_error("config: keys must be option names (str), got " + describe(k));
      const std::string key = k.cast<std::string>();
      std::string value;
      if (py::isinstance<py::bool_>(v)) value = v.cast<bool>() ? "true" : "false";
      else if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::isinstance<py::str>(v))
        value = py::str(v).cast<std::string>();
      else throw py::type_error("config['" + key + "']: expected a str, int, float or bool, got " + describe(v));
      entries.push_back({cli::normalise_config_key(key), value, 0});
    }
    args.load_config(std::move(entries), "dict");
  } else if (!config.is_none()) {
    args.load_config(path_from(config, "config (a dict or a config file)"));
  }
  pipeline::RunnerConfig rc = cli::read_runner_options(args);
  args.finish();
  return rc;
}

class PyPipeline {
  // A view of the map from a camera-to-world pose (a Pipeline method), with the GIL released.
  template <typename Render>
  auto render(const py::object& pose, Render method) {
    const Eigen::Isometry3d at = pose_from(pose, "pose");
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    return (runner_->pipeline()->*method)(at);
  }

public:
  PyPipeline(const io::Intrinsics& k, const std::optional<std::string>& mode, const py::object& model,
             const py::object& device, const py::object& config, const py::object& initial_pose, double depth_scale,
             bool validation)
      : depth_scale_(depth_scale) {
    pipeline::RunnerConfig rc = runner_config(config);
    if (mode) {
      try {
        rc.pipeline.semantic.fusion.mode = semantic::parse_mode(*mode);
      } catch (const std::invalid_argument& e) {
        throw py::value_error(std::string("semap.Pipeline: mode: ") + e.what());
      }
    }
    if (!model.is_none()) rc.pipeline.model = path_from(model, "model");
    cli::check_runner_options("semap.Pipeline", rc);
    if (!(depth_scale >= 0)) throw py::value_error("semap.Pipeline: depth_scale must be >= 0");
    const Eigen::Isometry3d start =
        initial_pose.is_none() ? Eigen::Isometry3d::Identity() : pose_from(initial_pose, "initial_pose");

    gpu::ContextConfig cc;
    if (device.is_none()) {
      cli::apply_device_environment(cc);
    } else {
      cc.device = py::isinstance<py::int_>(device) ? std::to_string(device.cast<long>()) : device.cast<std::string>();
      cc.device_origin = "device";
    }
    cc.validation = cc.synchronization_validation = validation;
    cc.pipeline_cache = cli::default_pipeline_cache_path();
    {
      py::gil_scoped_release release;
      ctx_ = std::make_unique<gpu::Context>(cc);
      runner_ = std::make_unique<pipeline::Runner>(*ctx_, k, "python frames", rc);
      runner_->on_warning = [this](const std::string& m) { warnings_.push_back(m); };
      runner_->start(start);
    }
    intrinsics_ = k;
  }

  FrameResult process_arrays(const py::object& rgb, const py::object& depth, std::optional<double> timestamp,
                             const py::object& gt_pose, const py::object& labels, bool maps) {
    const std::size_t index = frames() + skipped();
    const Frame f = make_frame(rgb, depth, timestamp ? *timestamp : double(index) / 30.0, gt_pose, labels, index, "",
                               depth_scale_, false, intrinsics_.width, intrinsics_.height);
    return process(f.frame, maps);
  }

  FrameResult process(const io::Frame& frame, bool maps) {
    pipeline::FrameReport report;
    std::vector<std::uint8_t> classes;
    std::vector<std::uint32_t> labels;
    std::map<std::string, double> stages;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      try {
        report = runner_->feed(frame);
        frame.rgb.copyTo(last_rgb_);  // for save()'s frame_final.png
      } catch (...) {
        skipped_ += 1;
        throw;
      }
      auto& p = *runner_->pipeline();
      if (maps) {
        classes = p.class_map(report.pose);
        labels = p.label_map(report.pose);
      }
      stages = p.last_stage_ms();
    }
    emit_warnings(warnings_);
    FrameResult r;
    r.frame = frame.index;
    r.timestamp = frame.timestamp;
    r.pose = pose_array(report.pose);
    r.tracked = report.tracked;
    r.fused = report.fused;
    r.tracking_failure = report.tracking_failure;
    r.wall_ms = report.wall_ms;
    for (const auto& [name, ms] : stages) r.stages_ms[py::str(name)] = ms;
    const auto h = py::ssize_t(intrinsics_.height), w = py::ssize_t(intrinsics_.width);
    r.class_map = maps ? py::object(take_vector(std::move(classes), {h, w})) : py::none();
    r.label_map = maps ? py::object(labels_view(std::move(labels), {h, w})) : py::none();
    return r;
  }

  // The map seen from any camera-to-world pose: classes, or segment labels.
  py::array class_map(const py::object& pose) {
    return take_vector(render(pose, &pipeline::Pipeline::class_map), {intrinsics_.height, intrinsics_.width});
  }
  py::array label_map(const py::object& pose) {
    return labels_view(render(pose, &pipeline::Pipeline::label_map), {intrinsics_.height, intrinsics_.width});
  }

  py::dict map_arrays() {
    auto* owned = new semantic::SurfelSemantics;
    py::capsule base(owned, [](void* p) { delete static_cast<semantic::SurfelSemantics*>(p); });
    {
      py::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      *owned = runner_->pipeline()->surfel_semantics();
    }
    const auto n = py::ssize_t(owned->surfels.size());
    const auto f32 = py::dtype::of<float>();
    const auto* bytes = reinterpret_cast<const char*>(owned->surfels.data());
    constexpr py::ssize_t stride = sizeof(slam::Surfel);
    // Views into the downloaded surfels (no copy): empty arrays for an empty map.
    const auto strided = [&](const py::dtype& dtype, std::size_t offset, py::ssize_t columns) {
      std::vector<py::ssize_t> shape{n}, strides{stride};
      if (columns > 1) shape.push_back(columns), strides.push_back(py::ssize_t(dtype.itemsize()));
      if (n == 0) return py::array(dtype, shape);
      return py::array(dtype, shape, strides, bytes + offset, base);
    };
    const auto packed = [&](const py::dtype& dtype, const void* data) {
      if (n == 0) return py::array(dtype, std::vector<py::ssize_t>{0});
      return py::array(dtype, std::vector<py::ssize_t>{n}, std::vector<py::ssize_t>{py::ssize_t(dtype.itemsize())}, data, base);
    };
    py::dict d;
    d["positions"] = strided(f32, offsetof(slam::Surfel, pos_conf), 3);
    d["normals"] = strided(f32, offsetof(slam::Surfel, normal_radius), 3);
    d["colours"] = strided(f32, offsetof(slam::Surfel, color_time), 3);
    d["radii"] = strided(f32, offsetof(slam::Surfel, normal_radius) + 12, 1);
    d["confidences"] = strided(f32, offsetof(slam::Surfel, pos_conf) + 12, 1);
    d["updated"] = strided(f32, offsetof(slam::Surfel, color_time) + 12, 1);
    d["created"] = strided(py::dtype::of<std::uint32_t>(), offsetof(slam::Surfel, label_created) + 4, 1);
    d["labels"] = packed(py::dtype::of<std::int32_t>(), owned->labels.data());
    d["classes"] = packed(py::dtype::of<std::uint8_t>(), owned->classes.data());
    d["class_confidences"] = packed(f32, owned->confidence.data());
    return d;
  }

  py::tuple trajectory() {
    exporter::Trajectory t;
    {
      std::lock_guard lock(mutex_);  // host-side copy only: no need to release the GIL
      t = runner_->trajectory();
    }
    return trajectory_tuple(t);
  }

  static py::tuple trajectory_tuple(const exporter::Trajectory& t) {
    const auto n = py::ssize_t(t.size());
    py::array_t<double> stamps(n), poses({n, py::ssize_t(4), py::ssize_t(4)});
    auto s = stamps.mutable_unchecked<1>();
    auto p = poses.mutable_unchecked<3>();
    for (py::ssize_t i = 0; i < n; ++i) {
      s(i) = t[std::size_t(i)].timestamp;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) p(i, r, c) = t[std::size_t(i)].pose.matrix()(r, c);
    }
    return py::make_tuple(stamps, poses);
  }

  py::object save(const py::object& dir, bool maps, bool views) {
    const std::filesystem::path folder = path_from(dir, "save: dir");
    std::string text;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      pipeline::ResultsOptions ro;
      ro.maps = maps;
      ro.views = views;
      ro.last_rgb = last_rgb_;
      text = exporter::stats_json(pipeline::write_results(folder, *runner_, ro));
    }
    emit_warnings(warnings_);
    return json_loads(text);
  }

  py::object stats() {
    std::string text;
    {
      std::lock_guard lock(mutex_);
      text = exporter::stats_json(runner_->stats());
    }
    return json_loads(text);
  }

  py::object evaluation() {
    std::lock_guard lock(mutex_);
    if (runner_->evaluation().empty()) return py::none();
    return json_loads(exporter::semantic_summary_json(runner_->evaluation().summary()));
  }

  py::dict stage_medians() {
    std::lock_guard lock(mutex_);
    py::dict d;
    for (const auto& [name, ms] : runner_->pipeline()->stage_medians()) d[py::str(name)] = ms;
    return d;
  }

  std::vector<std::string> validation_messages() const { return ctx_->validation_messages(); }
  void clear_validation_messages() { ctx_->clear_validation_messages(); }
  const io::Intrinsics& intrinsics() const { return intrinsics_; }
  std::string mode() const { return semantic::mode_name(runner_->config().pipeline.semantic.fusion.mode); }
  std::string device() const { return ctx_->info().name; }
  std::size_t frames() const {
    std::lock_guard lock(mutex_);
    return runner_->trajectory().size();
  }
  std::size_t skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
  }
  std::string stop_reason() const {
    std::lock_guard lock(mutex_);
    return pipeline::stop_reason_name(runner_->stop_reason());
  }
  std::size_t surfels() const {
    std::lock_guard lock(mutex_);
    return runner_->pipeline()->slam().map().counts().surfels;
  }
  std::size_t labels() const {
    std::lock_guard lock(mutex_);
    return runner_->pipeline()->semantic().counts().labels;
  }

private:
  std::unique_ptr<gpu::Context> ctx_;
  std::unique_ptr<pipeline::Runner> runner_;  // after ctx_: destroyed first
  io::Intrinsics intrinsics_{};
  double depth_scale_ = 0;
  std::size_t skipped_ = 0;
  std::vector<std::string> warnings_;
  mutable std::mutex mutex_;
  cv::Mat last_rgb_;  // the last frame fed
};

}  // namespace

void add_pipeline(py::module_& m) {
  py::class_<FrameResult>(m, "FrameResult", "What Pipeline.process reports for one frame.")
      .def_readonly("frame", &FrameResult::frame)
      .def_readonly("timestamp", &FrameResult::timestamp)
      .def_readonly("pose", &FrameResult::pose, "4x4 float64 camera-to-world (the tracked pose, or the last good one)")
      .def_readonly("tracked", &FrameResult::tracked)
      .def_readonly("fused", &FrameResult::fused)
      .def_readonly("tracking_failure", &FrameResult::tracking_failure, "why tracking was rejected, '' when tracked")
      .def_readonly("class_map", &FrameResult::class_map, "uint8 HxW class per pixel seen from the pose (0 unknown)")
      .def_readonly("label_map", &FrameResult::label_map, "int32 HxW segment label per pixel (-1 none)")
      .def_readonly("stages_ms", &FrameResult::stages_ms, "GPU ms per stage of this frame")
      .def_readonly("wall_ms", &FrameResult::wall_ms, "wall-clock ms of the frame in the engine")
      .def("__repr__", [](const FrameResult& r) {
        return "<semap.FrameResult frame " + std::to_string(r.frame) + (r.tracked ? " tracked" : " lost") + " " +
               std::to_string(r.wall_ms) + " ms>";
      });

  py::class_<PyPipeline>(m, "Pipeline", "The whole per-frame flow: dense SLAM, the Low-Res Net, segmentation and fusion.")
      .def(py::init<const io::Intrinsics&, const std::optional<std::string>&, const py::object&, const py::object&,
                    const py::object&, const py::object&, double, bool>(),
           py::arg("intrinsics"), py::kw_only(), py::arg("mode") = py::none(), py::arg("model") = py::none(),
           py::arg("device") = py::none(), py::arg("config") = py::none(), py::arg("initial_pose") = py::none(),
           py::arg("depth_scale") = 5000.0, py::arg("validation") = false)
      .def("process",
           [](PyPipeline& p, const Frame& f, bool maps) { return p.process(f.frame, maps); },
           py::arg("frame"), py::kw_only(), py::arg("maps") = true)
      .def("process", &PyPipeline::process_arrays, py::arg("rgb"), py::arg("depth"), py::arg("timestamp") = py::none(),
           py::kw_only(), py::arg("gt_pose") = py::none(), py::arg("labels") = py::none(), py::arg("maps") = true)
      .def("class_map", &PyPipeline::class_map, py::arg("pose"))
      .def("label_map", &PyPipeline::label_map, py::arg("pose"))
      .def("_map_arrays", &PyPipeline::map_arrays)
      .def("trajectory", &PyPipeline::trajectory)
      .def("save", &PyPipeline::save, py::arg("dir"), py::kw_only(), py::arg("maps") = true, py::arg("views") = true)
      .def("stats", &PyPipeline::stats)
      .def("evaluation", &PyPipeline::evaluation)
      .def("stage_medians", &PyPipeline::stage_medians)
      .def_property_readonly("validation_messages", &PyPipeline::validation_messages)
      .def("clear_validation_messages", &PyPipeline::clear_validation_messages)
      .def_property_readonly("intrinsics", &PyPipeline::intrinsics)
      .def_property_readonly("mode", &PyPipeline::mode)
      .def_property_readonly("device", &PyPipeline::device)
      .def_property_readonly("frames", &PyPipeline::frames)
      .def_property_readonly("skipped", &PyPipeline::skipped)
      .def_property_readonly("stop_reason", &PyPipeline::stop_reason)
      .def_property_readonly("surfels", &PyPipeline::surfels)
      .def_property_readonly("labels", &PyPipeline::labels);
}

py::tuple trajectory_tuple(const exporter::Trajectory& t) { return PyPipeline::trajectory_tuple(t); }

}  // namespace semap::python
