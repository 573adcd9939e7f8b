// TUM / ICL-NUIM folders: association and interpolation against hand-computed values, a fixture
// folder the test writes itself, every bad input the issue lists, and the real folders in
// ../shared/data when present.
#include "io/tum_source.hpp"
#include "io_fixture.hpp"
#include "support/data.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>

namespace semap::io {
namespace {

using test::expect_io_error;
using test::write_image;
using test::write_text;
namespace fs = std::filesystem;

TEST(Associate, NearestWithinToleranceEachStampOnce) {
  // 1.3 has no partner within 0.02 s; 1.5 none either.
  const std::vector<double> a{1.0, 1.1, 1.2, 1.3}, b{0.99, 1.105, 1.19, 1.5};
  const auto m = associate(a, b, 0.02);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], std::make_pair(std::size_t{0}, std::size_t{0}));
  EXPECT_EQ(m[1], std::make_pair(std::size_t{1}, std::size_t{1}));
  EXPECT_EQ(m[2], std::make_pair(std::size_t{2}, std::size_t{2}));
}

TEST(Associate, GreedyByDifferenceLikeAssociatePy) {
  // Both colour stamps are within 0.02 of 1.008; the closer one (1.01, 0.002 away) takes it,
  // leaving 1.0 with nothing.
  const auto m = associate({1.0, 1.01}, {1.008}, 0.02);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], std::make_pair(std::size_t{1}, std::size_t{0}));
  // With an offset of 0.5 s added to the second list.
  const auto shifted = associate({1.5, 1.6}, {1.0, 1.1}, 0.01, 0.5);
  ASSERT_EQ(shifted.size(), 2u);
  EXPECT_EQ(shifted[1], std::make_pair(std::size_t{1}, std::size_t{1}));
}

StampedPose pose(double t, double angle_z, Eigen::Vector3d translation) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = translation;
  return {t, p};
}

TEST(InterpolatePose, LinearTranslationSlerpRotation) {
  const std::vector<StampedPose> poses{pose(0.0, 0.0, {0, 0, 0}), pose(1.0, M_PI / 2, {1, 2, 3})};
  const auto p = interpolate_pose(poses, 0.25, 2.0, 0.02);
  ASSERT_TRUE(p);
  EXPECT_NEAR((p->translation() - Eigen::Vector3d(0.25, 0.5, 0.75)).norm(), 0.0, 1e-12);
  const Eigen::AngleAxisd aa(p->linear());
  EXPECT_NEAR(aa.angle(), M_PI / 8, 1e-9);  // a quarter of 90 degrees
  EXPECT_NEAR(aa.axis().z(), 1.0, 1e-9);
  // Exactly on a recorded stamp: that pose.
  EXPECT_NEAR((interpolate_pose(poses, 1.0, 2.0, 0.02)->translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-12);
  // Gap larger than allowed: only a nearby recorded pose will do.
  EXPECT_FALSE(interpolate_pose(poses, 0.5, 0.5, 0.02));
  EXPECT_TRUE(interpolate_pose(poses, 0.99, 0.5, 0.02));
  // Outside the recorded range.
  EXPECT_FALSE(interpolate_pose(poses, 1.5, 2.0, 0.02));
  EXPECT_TRUE(interpolate_pose(poses, 1.015, 2.0, 0.02));
}

// A 640x480 TUM folder with three frames whose values are known per 2x2 block.
void make_folder(const fs::path& dir, int frames = 3) {
  std::string rgb_txt = "# colour\n", depth_txt = "# depth\n", gt = "# timestamp tx ty tz qx qy qz qw\n";
  for (int k = 0; k < frames; ++k) {
    cv::Mat bgr(480, 640, CV_8UC3), depth(480, 640, CV_16UC1), labels(480, 640, CV_8UC1, cv::Scalar(12));
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t(10 * k), std::uint8_t((y / 2) % 256), std::uint8_t((x / 2) % 256));
        depth.at<std::uint16_t>(y, x) = std::uint16_t(5000 + 10 * (x / 2));  // 1 m + 2 mm per block column
      }
    // Block (0,0): two valid 1 m pixels and two holes -> 1 m. Block (1,0): three at 1 m and one
    // at 3 m (a discontinuity) -> 1 m. Block (2,0): all 65535 (invalid code) -> 0.
    depth.at<std::uint16_t>(1, 0) = depth.at<std::uint16_t>(1, 1) = 0;
    depth.at<std::uint16_t>(0, 0) = depth.at<std::uint16_t>(0, 1) = 5000;
    for (int y = 0; y < 2; ++y)
      for (int x = 2; x < 4; ++x) depth.at<std::uint16_t>(y, x) = 5000;
    depth.at<std::uint16_t>(1, 3) = 15000;
    for (int y = 0; y < 2; ++y)
      for (int x = 4; x < 6; ++x) depth.at<std::uint16_t>(y, x) = 65535;
    labels.at<std::uint8_t>(0, 0) = labels.at<std::uint8_t>(0, 1) = labels.at<std::uint8_t>(1, 0) = 1;
    labels.at<std::uint8_t>(1, 1) = 5;
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", k);
    write_image(dir / "rgb" / name, bgr);
    write_image(dir / "depth" / name, depth);
    write_image(dir / "labels" / name, labels);
    char line[128];
    std::snprintf(line, sizeof line, "%.6f rgb/%s\n", 1.0 + k / 30.0, name);
    rgb_txt += line;
    std::snprintf(line, sizeof line, "%.6f depth/%s\n", 1.0 + k / 30.0 + 0.005, name);
    depth_txt += line;
  }
  // Poses every 20 ms, moving along x at 1 m/s: the pose at time t has x = t.
  for (int i = 0; i < 10; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%.6f %.6f 0 0 0 0 0 1\n", 0.99 + 0.02 * i, 0.99 + 0.02 * i);
    gt += line;
  }
  write_text(dir / "rgb.txt", rgb_txt);
  write_text(dir / "depth.txt", depth_txt);
  write_text(dir / "groundtruth.txt", gt);
}

using TumFolder = test::ScratchTest;

TEST_F(TumFolder, ReadsHalvesAndInterpolates) {
  make_folder(dir());
  auto src = open_source(dir(), options());
  EXPECT_TRUE(warned("no camera.txt"));  // fell back to the kinect preset, and said so
  const Intrinsics& k = src->intrinsics();
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_FLOAT_EQ(k.fx, 262.5f);
  EXPECT_FLOAT_EQ(k.cx, 159.5f);  // (319.5 + 0.5) / 2 - 0.5
  EXPECT_FLOAT_EQ(k.cy, 119.5f);
  ASSERT_EQ(src->size(), std::optional<std::size_t>(3));
  for (int n = 0; n < 3; ++n) {
    auto f = src->next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, std::size_t(n));
    EXPECT_NEAR(f->timestamp, 1.0 + n / 30.0 + 0.005, 1e-6);  // the depth's time
    EXPECT_NEAR(f->colour_timestamp, 1.0 + n / 30.0, 1e-6);
    ASSERT_EQ(f->rgb.type(), CV_8UC3);
    ASSERT_EQ(f->depth.type(), CV_32FC1);
    ASSERT_EQ(f->rgb.size(), cv::Size(320, 240));
    // Colour in RGB order, blocks averaged: (x, y, 10k) per block.
    EXPECT_EQ(f->rgb.at<cv::Vec3b>(7, 9), cv::Vec3b(9, 7, std::uint8_t(10 * n)));
    EXPECT_FLOAT_EQ(f->depth.at<float>(0, 0), 1.0f);  // holes not averaged in
    EXPECT_FLOAT_EQ(f->depth.at<float>(0, 1), 1.0f);  // far side of the edge not averaged in
    EXPECT_FLOAT_EQ(f->depth.at<float>(0, 2), 0.0f);  // 65535 = invalid
    EXPECT_NEAR(f->depth.at<float>(5, 100), 1.0f + 0.002f * 100, 1e-6);
    ASSERT_TRUE(f->gt_pose);
    EXPECT_NEAR(f->gt_pose->translation().x(), f->timestamp, 1e-5);  // interpolated at the depth's time
    ASSERT_EQ(f->labels.type(), CV_8UC1);
    EXPECT_EQ(f->labels.at<std::uint8_t>(0, 0), 1);  // majority of {1, 1, 1, 5}
    EXPECT_EQ(f->labels.at<std::uint8_t>(10, 10), 12);
  }
  EXPECT_FALSE(src->next());
}

TEST_F(TumFolder, StartLimitScaleCodesAndCameraFile) {
  make_folder(dir());
  write_text(dir() / "camera.txt", "# test camera\nwidth 640\nheight 480\nfx 500\nfy 510\ncx 320\ncy 240\ndepth_scale 1000\n");
  SourceOptions o = options();
  o.start = 1;
  o.max_frames = 1;
  o.invalid_depth = {0};  // 65535 now counts as a reading
  auto src = open_source(dir(), o);
  EXPECT_FLOAT_EQ(src->intrinsics().fx, 250.0f);
  EXPECT_FLOAT_EQ(src->intrinsics().fy, 255.0f);
  EXPECT_FLOAT_EQ(src->intrinsics().cx, 159.75f);
  EXPECT_EQ(src->size(), std::optional<std::size_t>(1));
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 1u);
  EXPECT_FLOAT_EQ(f->depth.at<float>(0, 0), 5.0f);     // 5000 / 1000 (the camera file's scale)
  EXPECT_FLOAT_EQ(f->depth.at<float>(0, 2), 65.535f);  // no longer an invalid code
  EXPECT_FALSE(src->next());
  // An explicit scale and preset win over the camera file.
  o.depth_scale = 5000;
  o.intrinsics_preset = "freiburg1";
  o.start = 0;
  auto fr1 = open_source(dir(), o);
  EXPECT_NEAR(fr1->intrinsics().fx, 517.3f / 2, 1e-4);
  EXPECT_FLOAT_EQ(fr1->next()->depth.at<float>(0, 0), 1.0f);
  // Full resolution on request.
  o.width = 640, o.height = 480;
  EXPECT_EQ(open_source(dir(), o)->next()->depth.cols, 640);
}

// Colour and depth stamped apart by different amounts per frame (as TUM fr1's are, up to 20 ms),
// ground truth at 100 Hz turning 90°/s about z: each frame carries its depth's time and the pose
// interpolated there (a colour-time pose would be off by up to 1.6°); SourceOptions::pose_time
// selects the colour's time instead. Association pairs the nearest stamps, not the list order.
TEST_F(TumFolder, FramesCarryTheDepthTimeAndTheGroundTruthThere) {
  make_folder(dir());
  const double colour[3] = {2.000, 2.034, 2.066}, depth[3] = {2.018, 2.0305, 2.0825};  // +18, -3.5, +16.5 ms
  std::string rgb_txt, depth_txt, gt;
  char line[128];
  for (int k = 0; k < 3; ++k) {
    std::snprintf(line, sizeof line, "%.6f rgb/%06d.png\n", colour[k], k);
    rgb_txt += line;
  }
  for (int k : {2, 0, 1}) {  // out of order: sorted with a warning, then associated by time
    std::snprintf(line, sizeof line, "%.6f depth/%06d.png\n", depth[k], k);
    depth_txt += line;
  }
  const double rate = M_PI / 2;  // rad/s
  for (int i = 0; i <= 20; ++i) {
    const double t = 1.99 + 0.01 * i, half = 0.5 * rate * (t - 1.99);
    std::snprintf(line, sizeof line, "%.6f %.6f 0 0 0 0 %.9f %.9f\n", t, t, std::sin(half), std::cos(half));
    gt += line;
  }
  write_text(dir() / "rgb.txt", rgb_txt);
  write_text(dir() / "depth.txt", depth_txt);
  write_text(dir() / "groundtruth.txt", gt);
  for (const auto when : {SourceOptions::PoseTime::depth, SourceOptions::PoseTime::colour}) {
    SourceOptions o = options();
    o.pose_time = when;
    auto src = open_source(dir(), o);
    for (int k = 0; k < 3; ++k) {
      auto f = src->next();
      ASSERT_TRUE(f);
      const double t = when == SourceOptions::PoseTime::depth ? depth[k] : colour[k];
      EXPECT_NEAR(f->timestamp, t, 1e-6) << k;
      EXPECT_NEAR(f->colour_timestamp, colour[k], 1e-6) << k;
      ASSERT_TRUE(f->gt_pose) << k;
      EXPECT_NEAR(f->gt_pose->translation().x(), t, 1e-6) << k;
      const Eigen::AngleAxisd aa(f->gt_pose->linear());
      EXPECT_NEAR(aa.angle(), rate * (t - 1.99), 1e-6) << k;  // slerp between the 10 ms samples
      EXPECT_EQ(f->rgb.at<cv::Vec3b>(7, 9)[2], std::uint8_t(10 * k)) << "colour image " << k;
    }
    EXPECT_FALSE(src->next());
  }
  EXPECT_TRUE(warned("earlier than the line before"));
}

TEST_F(TumFolder, CameraFromTheSequenceName) {
  make_folder(dir() / "rgbd_dataset_freiburg2_desk", 1);
  make_folder(dir() / "living_room_traj0_frei_png", 1);
  EXPECT_NEAR(open_source(dir() / "rgbd_dataset_freiburg2_desk", options())->intrinsics().fx, 520.9f / 2, 1e-4);
  EXPECT_NEAR(open_source(dir() / "living_room_traj0_frei_png", options())->intrinsics().fx, 481.2f / 2, 1e-4);
  EXPECT_FALSE(warned("no camera.txt")) << "both names say which camera";
}

// Whether depth is registered to colour (FrameSource::depth_registered, which decides whether
// tracking uses the colour): camera.txt's depth_registered, else the dataset the folder is named
// after (7-Scenes ships raw depth), else registered as TUM and ICL-NUIM are; SourceOptions
// overrides all of it, also through the prefetching wrapper.
TEST_F(TumFolder, DepthRegistrationFromCameraFileNameAndOverride) {
  make_folder(dir() / "rgbd_dataset_freiburg1_rpy", 1);
  make_folder(dir() / "7scenes-chess", 1);
  make_folder(dir() / "own", 1);
  const std::string camera = "width 640\nheight 480\nfx 500\nfy 500\ncx 320\ncy 240\n";
  write_text(dir() / "own" / "camera.txt", camera + "depth_registered 0\n");
  for (const bool prefetch : {false, true}) {
    SourceOptions o = options();
    o.prefetch = prefetch;
    EXPECT_TRUE(open_source(dir() / "rgbd_dataset_freiburg1_rpy", o)->depth_registered());
    EXPECT_FALSE(open_source(dir() / "7scenes-chess", o)->depth_registered());
    EXPECT_FALSE(open_source(dir() / "own", o)->depth_registered());
    EXPECT_FALSE(read_tum_folder(dir() / "own", o).depth_registered);
    o.depth_registered = true;
    EXPECT_TRUE(open_source(dir() / "7scenes-chess", o)->depth_registered());
    EXPECT_TRUE(open_source(dir() / "own", o)->depth_registered());
    o.depth_registered = false;
    EXPECT_FALSE(open_source(dir() / "rgbd_dataset_freiburg1_rpy", o)->depth_registered());
  }
  // The camera file's key beats the name; anything but 0 or 1 is refused with the file and line.
  write_text(dir() / "7scenes-chess" / "camera.txt", camera + "depth_registered 1\n");
  EXPECT_TRUE(open_source(dir() / "7scenes-chess", options())->depth_registered());
  write_text(dir() / "own" / "camera.txt", camera + "depth_registered 2\n");
  expect_io_error([&] { open_source(dir() / "own", options()); }, {"camera.txt:7", "depth_registered = 2"});
  // The synthetic rooms render colour and depth from one camera.
  EXPECT_TRUE(open_source("synth:3", options())->depth_registered());
}

TEST_F(TumFolder, MissingAndUnreadableFiles) {
  make_folder(dir());
  expect_io_error([&] { open_source(dir() / "nope", options()); }, {"nope", "no such"});
  fs::remove(dir() / "depth.txt");
  expect_io_error([&] { open_source(dir(), options()); }, {"depth.txt", "missing"});
  make_folder(dir());
  fs::remove(dir() / "rgb" / "000001.png");
  {
    auto src = open_source(dir(), options());
    EXPECT_TRUE(src->next());
    expect_io_error([&] { src->next(); }, {"000001.png", "frame 1", "missing"});
  }
  make_folder(dir());
  write_text(dir() / "depth" / "000000.png", "this is not a png");
  expect_io_error([&] { open_source(dir(), options())->next(); }, {"000000.png", "frame 0", "cannot decode"});
}

TEST_F(TumFolder, WrongSizesAndTypes) {
  make_folder(dir());
  write_image(dir() / "depth" / "000000.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(3)));
  expect_io_error([&] { open_source(dir(), options())->next(); }, {"000000.png", "16-bit"});
  make_folder(dir());
  write_image(dir() / "depth" / "000002.png", cv::Mat(240, 320, CV_16UC1, cv::Scalar(5000)));
  {
    auto src = open_source(dir(), options());
    src->next(), src->next();
    expect_io_error([&] { src->next(); }, {"000002.png", "frame 2", "320x240"});
  }
  make_folder(dir());
  write_image(dir() / "rgb" / "000000.png", cv::Mat(480, 640, CV_16UC3, cv::Scalar(1, 2, 3)));
  expect_io_error([&] { open_source(dir(), options())->next(); }, {"000000.png", "8-bit"});
  // A processing size the images cannot be brought to.
  make_folder(dir());
  SourceOptions o = options();
  o.width = 300, o.height = 200;
  expect_io_error([&] { open_source(dir(), o); }, {"640x480", "300x200"});
}

TEST_F(TumFolder, AllZeroDepthWarnsWithFileAndFrame) {
  make_folder(dir());
  write_image(dir() / "depth" / "000001.png", cv::Mat(480, 640, CV_16UC1, cv::Scalar(0)));
  auto src = open_source(dir(), options());
  src->next();
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(cv::countNonZero(f->depth), 0);
  EXPECT_TRUE(warned("000001.png (frame 1): depth has no valid pixel"));
}

TEST_F(TumFolder, OutOfOrderTimestampsAreSortedWithAWarning) {
  make_folder(dir());
  write_text(dir() / "rgb.txt", "1.066667 rgb/000002.png\n1.000000 rgb/000000.png\n1.033333 rgb/000001.png\n");
  auto src = open_source(dir(), options());
  EXPECT_TRUE(warned("rgb.txt:2"));
  EXPECT_EQ(src->next()->name, "000000.png");
  EXPECT_EQ(src->next()->name, "000001.png");
}

TEST_F(TumFolder, MalformedListsAndUnknownClassIds) {
  make_folder(dir());
  write_text(dir() / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n1.02 zero 0 0 0 0 0 1\n");
  expect_io_error([&] { open_source(dir(), options()); }, {"groundtruth.txt:2"});
  make_folder(dir());
  cv::Mat labels(480, 640, CV_8UC1, cv::Scalar(3));
  labels.at<std::uint8_t>(17, 33) = 20;
  write_image(dir() / "labels" / "000000.png", labels);
  expect_io_error([&] { open_source(dir(), options())->next(); }, {"000000.png", "frame 0", "class id 20", "(33, 17)"});
  // Colour and depth that never come within the tolerance.
  make_folder(dir());
  write_text(dir() / "depth.txt", "5.0 depth/000000.png\n");
  expect_io_error([&] { open_source(dir(), options()); }, {"no colour and depth"});
}

TEST_F(TumFolder, PrefetchingDeliversTheSameFramesErrorsAndWarnings) {
  make_folder(dir(), 4);
  write_image(dir() / "depth" / "000001.png", cv::Mat(480, 640, CV_16UC1, cv::Scalar(0)));
  fs::remove(dir() / "rgb" / "000002.png");
  for (bool prefetch : {false, true}) {
    SCOPED_TRACE(prefetch ? "prefetch" : "direct");
    warnings_.clear();
    SourceOptions o = options();
    o.prefetch = prefetch;
    auto src = open_source(dir(), o);
    EXPECT_EQ(src->size(), std::optional<std::size_t>(4));
    const std::size_t construction_warnings = warnings_.size();
    auto f0 = src->next();
    ASSERT_TRUE(f0);
    EXPECT_EQ(warnings_.size(), construction_warnings) << "frame 1's warning must wait for frame 1";
    auto f1 = src->next();
    ASSERT_TRUE(f1);
    EXPECT_EQ(f1->index, 1u);
    EXPECT_TRUE(warned("000001.png (frame 1): depth has no valid pixel"));
    EXPECT_EQ(src->size(), std::optional<std::size_t>(2));
    expect_io_error([&] { src->next(); }, {"000002.png", "frame 2"});
    auto f3 = src->next();  // reading goes on after a bad frame
    ASSERT_TRUE(f3);
    EXPECT_EQ(f3->index, 3u);
    EXPECT_FLOAT_EQ(f3->depth.at<float>(5, 100), 1.2f);
    EXPECT_FALSE(src->next());
    EXPECT_EQ(src->size(), std::optional<std::size_t>(0));
  }
}

// ---- the real data ----------------------------------------------------------------------

TEST(RealData, SevenScenesFolder) {
  SEMAP_NEEDS_DATA("7scenes-a/rgb.txt");
  SourceOptions o;
  o.max_frames = 40;
  auto src = open_source(semap::test::data_dir() / "7scenes-a", o);
  EXPECT_FLOAT_EQ(src->intrinsics().fx, 292.5f);   // 585 / 2 from camera.txt
  EXPECT_FLOAT_EQ(src->intrinsics().cx, 159.75f);  // (320 + 0.5) / 2 - 0.5
  EXPECT_EQ(src->size(), std::optional<std::size_t>(40));
  EXPECT_FALSE(src->depth_registered()) << "7-Scenes' depth is the raw Kinect depth camera's";
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->rgb.size(), cv::Size(320, 240));
  ASSERT_TRUE(f->gt_pose);
  // groundtruth.txt line 1: 0.000000 -0.3404563 0.0164698 0.2965692 -0.0002124 -0.1608336 -0.1394795 0.9770762
  EXPECT_NEAR(f->gt_pose->translation().x(), -0.3404563, 1e-7);
  EXPECT_NEAR(f->gt_pose->translation().z(), 0.2965692, 1e-7);
  const Eigen::Quaterniond q(f->gt_pose->linear());
  EXPECT_NEAR(std::abs(q.w()), 0.9770762, 1e-6);
  // Millimetre depth (scale 1000) of an office: most pixels valid and between 0.3 and 5 m.
  std::vector<float> valid;
  for (int y = 0; y < f->depth.rows; ++y)
    for (int x = 0; x < f->depth.cols; ++x)
      if (f->depth.at<float>(y, x) > 0) valid.push_back(f->depth.at<float>(y, x));
  EXPECT_GT(valid.size(), 0.6 * 320 * 240);
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  EXPECT_GT(valid[valid.size() / 2], 0.3f);
  EXPECT_LT(valid[valid.size() / 2], 5.0f);
  std::size_t n = 1;
  double prev_t = f->timestamp;
  while (auto g = src->next()) {
    EXPECT_GT(g->timestamp, prev_t);
    EXPECT_TRUE(g->gt_pose);
    prev_t = g->timestamp, ++n;
  }
  EXPECT_EQ(n, 40u);
}

TEST(RealData, TumPair) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1");
  auto src = open_source(semap::test::data_dir() / "tum-pairs" / "pair1", {});
  ASSERT_EQ(src->size(), std::optional<std::size_t>(2));
  auto a = src->next(), b = src->next();
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(src->next());
  ASSERT_TRUE(a->gt_pose && b->gt_pose);
  EXPECT_NEAR(a->gt_pose->translation().x(), 1.3303, 1e-9);  // pose_prev.txt
  EXPECT_NEAR(b->gt_pose->translation().z(), 1.6302, 1e-9);  // pose_curr.txt
  // Consecutive frames: the camera moved by centimetres, not metres.
  EXPECT_LT((a->gt_pose->translation() - b->gt_pose->translation()).norm(), 0.1);
  const int valid = cv::countNonZero(a->depth);
  EXPECT_GT(valid, 320 * 240 / 2);
  double lo = 0, hi = 0;
  cv::minMaxLoc(a->depth, &lo, &hi);
  EXPECT_LT(hi, 10.0);  // depth / 5000 m
}

}  // namespace
}  // namespace semap::io
