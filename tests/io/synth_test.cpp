// Synthetic rooms: ground truth checked against an independent brute-force ray caster, labels,
// trajectories, the sensor model, determinism, and the written folders read back through the
// TUM source.
#include "base/classes.hpp"
#include "io/contact_sheet.hpp"
#include "io/synth_source.hpp"
#include "io/tum_source.hpp"
#include "io_fixture.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace semap::io {
namespace {

namespace fs = std::filesystem;
using synth::Room;

// Nearest hit of a world ray with any face, independent of the rasteriser: plane intersection
// and a point-in-polygon test per face.
struct Hit {
  float t = 1e30f;
  int face = -1;
};
Hit ray_cast(const Room& room, glm::vec3 o, glm::vec3 d) {
  Hit best;
  for (std::size_t i = 0; i < room.faces.size(); ++i) {
    const auto& f = room.faces[i];
    const float denom = glm::dot(f.normal, d);
    if (denom >= 0.0f) continue;  // back side
    const float t = glm::dot(f.corners[0] - o, f.normal) / denom;
    if (t <= 0.0f || t >= best.t) continue;
    const glm::vec3 p = o + t * d;
    bool inside = true;
    for (int k = 0; k < f.count && inside; ++k)
      inside = glm::dot(glm::cross(f.corners[(k + 1) % f.count] - f.corners[k], p - f.corners[k]), f.normal) >= 0.0f;
    if (inside) best = {t, int(i)};
  }
  return best;
}

glm::vec3 to_glm(const Eigen::Vector3d& v) { return {float(v.x()), float(v.y()), float(v.z())}; }

TEST(Synth, DepthAndLabelsMatchAnIndependentRayCaster) {
  SynthOptions o;
  o.seed = 11;
  o.width = 127, o.height = 61;  // odd on purpose
  o.render.sensor_noise = false;
  const SyntheticSource src(o);
  const Intrinsics k = src.intrinsics();
  std::size_t pixels = 0, depth_agree = 0, label_agree = 0;
  double max_plane_error = 0;
  for (std::size_t frame : {0u, 97u, 211u}) {
    const auto r = src.render_frame(frame);
    const Eigen::Isometry3d pose = src.pose_at(frame);
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x) {
        const float z = r.clean_depth.at<float>(y, x);
        ASSERT_GT(z, 0.0f) << "a closed room: every ray hits something";
        const Eigen::Vector3d pc(double((x - k.cx) / k.fx) * z, double((y - k.cy) / k.fy) * z, z);
        const glm::vec3 pw = to_glm(pose * pc);  // back-projected with the ground-truth pose
        const int face = r.face.at<std::int32_t>(y, x);
        // The back-projected point lies on the face the renderer says it hit.
        max_plane_error = std::max(max_plane_error, double(synth::distance_to_face(src.room().faces[std::size_t(face)], pw)));
        const glm::vec3 eye = to_glm(pose.translation());
        const Hit hit = ray_cast(src.room(), eye, glm::normalize(pw - eye));
        ++pixels;
        if (hit.face >= 0 && std::abs(hit.t - glm::length(pw - eye)) < 1e-3f * hit.t + 1e-4f) ++depth_agree;
        if (hit.face >= 0 && src.room().faces[std::size_t(hit.face)].cls == r.labels.at<std::uint8_t>(y, x)) ++label_agree;
        // Glass gives no depth even without noise.
        if (r.labels.at<std::uint8_t>(y, x) == cls::window && src.room().faces[std::size_t(face)].no_depth) {
          EXPECT_EQ(r.depth.at<float>(y, x), 0.0f);
        }
      }
  }
  EXPECT_LT(max_plane_error, 2e-3);
  // Pixel centres exactly on a polygon edge may go either way; nothing else may differ.
  EXPECT_GT(double(depth_agree), 0.995 * double(pixels)) << depth_agree << " of " << pixels;
  EXPECT_GT(double(label_agree), 0.995 * double(pixels)) << label_agree << " of " << pixels;
}

TEST(Synth, EveryClassAppearsInADefaultRoom) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SynthOptions o;
    o.seed = seed;
    o.width = 160, o.height = 120;
    o.render.sensor_noise = false;
    const SyntheticSource src(o);
    std::set<int> in_room, seen;
    for (const auto& f : src.room().faces) in_room.insert(f.cls);
    o.frames = 600;  // 20 s: once round the room
    for (std::size_t i = 0; i < o.frames; i += 8) {
      const auto r = src.render_frame(i);
      for (int y = 0; y < r.labels.rows; ++y)
        for (int x = 0; x < r.labels.cols; ++x) seen.insert(r.labels.at<std::uint8_t>(y, x));
    }
    for (int c = 1; c < class_count; ++c) {
      EXPECT_TRUE(in_room.count(c)) << "seed " << seed << ": no " << class_names[std::size_t(c)] << " in the room";
      EXPECT_TRUE(seen.count(c)) << "seed " << seed << ": " << class_names[std::size_t(c)] << " never seen in " << o.frames
                                 << " frames";
    }
    EXPECT_FALSE(seen.count(0)) << "every pixel of a closed room has a class";
  }
}

TEST(Synth, TrajectoriesAreSmoothAndStayInTheRoom) {
  for (auto motion : {synth::Motion::handheld, synth::Motion::fast}) {
    SynthOptions o;
    o.seed = 5;
    o.motion = motion;
    const SyntheticSource src(o);
    const glm::vec3 size = src.room().size;
    double max_step = 0, max_accel = 0, max_turn = 0;
    for (std::size_t i = 1; i + 1 < 600; ++i) {
      const Eigen::Isometry3d a = src.pose_at(i - 1), b = src.pose_at(i), c = src.pose_at(i + 1);
      const Eigen::Vector3d p = b.translation();
      ASSERT_GT(p.x(), 0.3);
      ASSERT_LT(p.x(), size.x - 0.3);
      ASSERT_GT(p.y(), 0.3);
      ASSERT_LT(p.y(), size.y - 0.3);
      ASSERT_GT(p.z(), 0.8);
      ASSERT_LT(p.z(), size.z - 0.3);
      EXPECT_NEAR((b.linear().transpose() * b.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
      EXPECT_NEAR(b.linear().determinant(), 1.0, 1e-9);
      max_step = std::max(max_step, (c.translation() - p).norm());
      max_accel = std::max(max_accel, (c.translation() - 2 * p + a.translation()).norm());
      max_turn = std::max(max_turn, Eigen::AngleAxisd(b.linear().transpose() * c.linear()).angle());
    }
    const bool fast = motion == synth::Motion::fast;
    // 30 Hz: handheld below ~0.6 m/s and ~40 deg/s, the fast variant below ~2 m/s and 150 deg/s;
    // the second difference (acceleration x dt^2) stays small: no jumps.
    EXPECT_LT(max_step, fast ? 0.07 : 0.02);
    EXPECT_LT(max_turn, (fast ? 5.0 : 1.4) * M_PI / 180.0);
    EXPECT_LT(max_accel, fast ? 0.01 : 0.003);
    EXPECT_GT(max_step, fast ? 0.02 : 0.004) << "the camera should move";
  }
}

TEST(Synth, KinectModel) {
  SynthOptions o;
  o.seed = 3;
  const SyntheticSource src(o);
  const double fb8 = 8.0 * 525.0 * 0.075;  // disparity x depth in 1/8 px at 640 columns
  std::size_t valid = 0, clean_valid = 0, checked = 0;
  double err_near = 0, err_far = 0;
  std::size_t n_near = 0, n_far = 0;
  for (std::size_t frame : {0u, 100u, 200u, 300u, 400u}) {
    const auto r = src.render_frame(frame);
    for (int y = 0; y < r.depth.rows; ++y)
      for (int x = 0; x < r.depth.cols; ++x) {
        const float z = r.depth.at<float>(y, x), c = r.clean_depth.at<float>(y, x);
        if (c > 0) ++clean_valid;
        if (z <= 0) continue;
        ++valid;
        ASSERT_LE(z, 4.5f) << "no depth past the maximum range";
        ASSERT_GE(z, 0.39f);
        ASSERT_NE(r.labels.at<std::uint8_t>(y, x), 0);
        const bool window_glass = src.room().faces[std::size_t(r.face.at<std::int32_t>(y, x))].no_depth;
        ASSERT_FALSE(window_glass) << "a reading on window glass";
        // Axial noise, measured away from discontinuities (where pixels may take the other side).
        bool smooth = x > 0 && y > 0 && x + 1 < r.depth.cols && y + 1 < r.depth.rows;
        for (int dy = -1; dy <= 1 && smooth; ++dy)
          for (int dx = -1; dx <= 1 && smooth; ++dx) smooth = std::abs(r.clean_depth.at<float>(y + dy, x + dx) - c) < 0.02f * c;
        if (!smooth) continue;
        if (c < 1.8f) err_near += std::abs(z - c), ++n_near;
        if (c > 3.0f) err_far += std::abs(z - c), ++n_far;
      }
  }
  // Quantised at the sensor's resolution: at 640x480 fb8 / z is an integer disparity (at
  // 320x240 a pixel averages its four sensor pixels, as a halved real frame does).
  SynthOptions full = o;
  full.width = 640;
  full.height = 480;
  const SyntheticSource sensor(full);
  const auto r640 = sensor.render_frame(100);
  for (int y = 0; y < r640.depth.rows && checked < 5000; ++y)
    for (int x = 0; x < r640.depth.cols && checked < 5000; ++x) {
      const float z = r640.depth.at<float>(y, x);
      if (z <= 0) continue;
      const double d = fb8 / z;
      ++checked;
      ASSERT_NEAR(d, std::round(d), 2e-3 * d) << x << "," << y;
    }
  EXPECT_EQ(checked, 5000u);
  // Most pixels return depth; some are lost to range, edges, shadows and glass.
  EXPECT_GT(double(valid), 0.6 * double(clean_valid));
  EXPECT_LT(double(valid), 0.99 * double(clean_valid));
  ASSERT_GT(n_near, 100u);
  ASSERT_GT(n_far, 100u);
  EXPECT_LT(err_near / double(n_near), 0.006);
  EXPECT_GT(err_far / double(n_far), 2.0 * err_near / double(n_near)) << "noise grows with depth";
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using SynthFiles = test::ScratchTest;

TEST_F(SynthFiles, SequenceIsDeterministicAndReadsBackThroughTheTumSource) {
  SynthOptions o;
  o.seed = 42;
  o.frames = 6;
  o.threads = 1;
  write_sequence(dir() / "a", o);
  o.threads = 3;
  write_sequence(dir() / "b", o);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir() / "a")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir() / "a");
    ASSERT_EQ(read_all(e.path()), read_all(dir() / "b" / rel)) << rel << " differs between 1 and 3 threads";
    ++files;
  }
  EXPECT_EQ(files, 6u * 3 + 4);  // rgb, depth, labels per frame + rgb.txt depth.txt groundtruth.txt camera.txt

  // What the folder holds is what the live source delivers.
  SourceOptions so = options();
  auto folder = open_source(dir() / "a", so);
  EXPECT_TRUE(warnings_.empty()) << warnings_.front();
  SyntheticSource live(o);
  EXPECT_FLOAT_EQ(folder->intrinsics().fx, live.intrinsics().fx);
  EXPECT_FLOAT_EQ(folder->intrinsics().cx, live.intrinsics().cx);
  for (int i = 0; i < 6; ++i) {
    auto f = folder->next();
    auto g = live.next();
    ASSERT_TRUE(f && g);
    EXPECT_EQ(cv::countNonZero(f->labels != g->labels), 0);
    cv::Mat diff;
    cv::absdiff(f->rgb, g->rgb, diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
    double max_depth_error = 0;
    cv::minMaxLoc(cv::abs(f->depth - g->depth), nullptr, &max_depth_error);
    EXPECT_LE(max_depth_error, 0.5 / 5000 + 1e-6);  // uint16 x 5000 rounding
    ASSERT_TRUE(f->gt_pose && g->gt_pose);
    EXPECT_LT((f->gt_pose->translation() - g->gt_pose->translation()).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(f->gt_pose->linear().transpose() * g->gt_pose->linear()).angle(), 1e-6);
  }
  EXPECT_FALSE(folder->next());
  // A different seed is a different room.
  o.seed = 43;
  o.frames = 1;
  write_sequence(dir() / "c", o);
  EXPECT_NE(read_all(dir() / "a" / "rgb" / "000000.png"), read_all(dir() / "c" / "rgb" / "000000.png"));
}

// A frame list that cannot be written whole (here: rgb.txt is /dev/full, as on a full disk) is an
// error naming it, not a folder with a truncated list and exit status 0.
TEST_F(SynthFiles, AListThatCannotBeWrittenWholeIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  SynthOptions o;
  o.seed = 42;
  o.frames = 2;
  o.threads = 1;
  fs::create_directories(dir() / "full");
  fs::create_symlink("/dev/full", dir() / "full" / "rgb.txt");
  try {
    write_sequence(dir() / "full", o);
    FAIL() << "writing into /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("rgb.txt"), std::string::npos) << e.what();
  }
}

TEST_F(SynthFiles, TrainingSetSplitsByRoom) {
  TrainingSetOptions o;
  o.seed = 9;
  o.rooms = 4;
  o.views = 3;
  o.width = 160, o.height = 120;
  const auto s = write_training_set(dir(), o);
  EXPECT_EQ(s.train_rooms, 3u);
  EXPECT_EQ(s.val_rooms, 1u);
  EXPECT_EQ(s.train.frames, 9u);
  EXPECT_EQ(s.val.frames, 3u);
  ASSERT_TRUE(fs::exists(dir() / "val" / "room_0003" / "labels" / "000002.png"));
  ASSERT_TRUE(fs::exists(dir() / "train" / "room_0000" / "camera.txt"));
  EXPECT_FALSE(fs::exists(dir() / "train" / "room_0003"));
  const std::string json = read_all(dir() / "dataset.json");
  EXPECT_NE(json.find("\"train\": {\"rooms\": 3, \"frames\": 9"), std::string::npos) << json;
  SourceOptions so = options();
  so.width = 160, so.height = 120;
  auto room = open_source(dir() / "train" / "room_0001", so);
  std::size_t n = 0;
  while (auto f = room->next()) {
    EXPECT_EQ(f->labels.size(), cv::Size(160, 120));
    EXPECT_TRUE(f->gt_pose);
    ++n;
  }
  EXPECT_EQ(n, 3u);
}

TEST(Synth, PrefetchChangesNothing) {
  SynthOptions o;
  o.seed = 21;
  o.frames = 4;
  o.width = 160, o.height = 120;
  SyntheticSource ahead(o);
  o.prefetch = false;
  SyntheticSource plain(o);
  for (int i = 0; i < 4; ++i) {
    auto a = ahead.next(), b = plain.next();
    ASSERT_TRUE(a && b);
    EXPECT_EQ(cv::countNonZero(a->rgb.reshape(1) != b->rgb.reshape(1)), 0);
    EXPECT_EQ(cv::countNonZero(a->depth != b->depth), 0);
  }
  EXPECT_FALSE(ahead.next());
}

TEST(ContactSheet, RowsOfRgbDepthAndPaletteLabels) {
  Frame f;
  f.rgb = cv::Mat(61, 127, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(61, 127, CV_32FC1, cv::Scalar(2.0f));
  f.depth.at<float>(5, 6) = 0.0f;
  f.labels = cv::Mat(61, 127, CV_8UC1, cv::Scalar(cls::sofa));
  f.name = "x";
  const cv::Mat sheet = contact_sheet({f, f}, "title");
  ASSERT_EQ(sheet.type(), CV_8UC3);
  EXPECT_EQ(sheet.cols, 3 * 127 + 2 * 4);
  const int top = sheet.rows - 4 - 61;  // the last row (rows are followed by a 4-pixel gap)
  EXPECT_EQ(sheet.at<cv::Vec3b>(top + 30, 60), cv::Vec3b(10, 20, 30));
  const auto sofa = class_colours[cls::sofa];
  EXPECT_EQ(sheet.at<cv::Vec3b>(top + 30, 2 * (127 + 4) + 60), cv::Vec3b(sofa.r, sofa.g, sofa.b));
  EXPECT_EQ(sheet.at<cv::Vec3b>(top + 5, 127 + 4 + 6), cv::Vec3b(0, 0, 0)) << "invalid depth is black";
  EXPECT_NE(sheet.at<cv::Vec3b>(top + 30, 127 + 4 + 60), cv::Vec3b(0, 0, 0));
}

TEST(Synth, OpenSourceMakesARoomOnTheFly) {
  SourceOptions o;
  o.start = 10;
  o.max_frames = 2;
  auto src = open_source("synth:7", o);
  EXPECT_EQ(src->size(), std::optional<std::size_t>(2));
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 10u);
  EXPECT_NEAR(f->timestamp, 10.0 / 30.0, 1e-12);
  EXPECT_EQ(f->rgb.size(), cv::Size(320, 240));
  EXPECT_TRUE(f->gt_pose);
  EXPECT_TRUE(src->next());
  EXPECT_FALSE(src->next());
  EXPECT_THROW(open_source("synth:seven", o), IoError);
}

}  // namespace
}  // namespace semap::io
