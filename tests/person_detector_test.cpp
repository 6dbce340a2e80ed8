// The person detector's start-up checks (a detector that cannot run stops the node before
// the flight), its bounded search, and the scoring against labels.

#include "cinemesh/onboard/detection_score.hpp"
#include "cinemesh/onboard/person_detector.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "scratch.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace cinemesh {
namespace {

// A minimal protobuf writer: enough of ONNX's ModelProto to make small networks here
// (no network can be downloaded on these machines).
class Proto {
 public:
  Proto& varint(int field, std::uint64_t value) {
    key(field, 0);
    put_varint(value);
    return *this;
  }
  Proto& bytes(int field, const std::string& value) {
    key(field, 2);
    put_varint(value.size());
    out_ += value;
    return *this;
  }
  Proto& message(int field, const Proto& inner) { return bytes(field, inner.out_); }
  const std::string& str() const { return out_; }

 private:
  void key(int field, int wire) { put_varint(static_cast<std::uint64_t>(field) << 3 | static_cast<std::uint64_t>(wire)); }
  void put_varint(std::uint64_t v) {
    do {
      const auto byte = static_cast<char>(v & 0x7F);
      v >>= 7;
      out_ += static_cast<char>(byte | (v ? 0x80 : 0));
    } while (v);
  }
  std::string out_;
};

Proto float_tensor_type(const std::vector<std::int64_t>& dims) {
  Proto shape;
  for (const std::int64_t d : dims) shape.message(1, Proto().varint(1, static_cast<std::uint64_t>(d)));
  return Proto().message(1, Proto().varint(1, 1 /* FLOAT */).message(2, shape));
}

Proto value_info(const std::string& name, const std::vector<std::int64_t>& dims) {
  return Proto().bytes(1, name).message(2, float_tensor_type(dims));
}

/// An ONNX network taking a [1, 3, size, size] picture: Identity (its output is the
/// picture itself) or, with @p reshape, the picture reshaped to that shape.
std::filesystem::path write_network(const std::string& name, int size, const std::vector<std::int64_t>& reshape) {
  Proto graph;
  if (reshape.empty()) {
    graph.message(1, Proto().bytes(1, "images").bytes(2, "output").bytes(3, "identity").bytes(4, "Identity"));
  } else {
    graph.message(1, Proto().bytes(1, "images").bytes(1, "shape").bytes(2, "output").bytes(3, "reshape").bytes(4, "Reshape"));
    // The target shape, an INT64 initializer of one axis.
    Proto shape_tensor;
    shape_tensor.varint(1, reshape.size()).varint(2, 7 /* INT64 */);
    for (const std::int64_t d : reshape) shape_tensor.varint(7, static_cast<std::uint64_t>(d));
    shape_tensor.bytes(8, "shape");
    graph.message(5, shape_tensor);
  }
  graph.bytes(2, "test");
  graph.message(11, value_info("images", {1, 3, size, size}));
  graph.message(12, value_info("output", reshape.empty() ? std::vector<std::int64_t>{1, 3, size, size} : reshape));
  const Proto model = Proto().varint(1, 7).bytes(2, "cinemesh-test").message(7, graph).message(8, Proto().bytes(1, "").varint(2, 13));
  std::filesystem::path file = testing::scratch_path(name);
  std::ofstream(file, std::ios::binary) << model.str();
  return file;
}

std::string start_up_error(const std::string& spec) {
  try {
    make_person_detector(parse_detector_spec(spec));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DetectorSpec, ParsesEachKindAndNamesWhatIsWrong) {
  EXPECT_EQ(parse_detector_spec("hog").kind, DetectorSpec::Kind::Hog);
  const DetectorSpec haar = parse_detector_spec("haar");
  EXPECT_EQ(haar.kind, DetectorSpec::Kind::Haar);
  EXPECT_EQ(haar.file.filename(), "haarcascade_fullbody.xml");
  const DetectorSpec onnx = parse_detector_spec("onnx:/models/yolo.onnx@320");
  EXPECT_EQ(onnx.kind, DetectorSpec::Kind::Onnx);
  EXPECT_EQ(onnx.file, "/models/yolo.onnx");
  EXPECT_EQ(onnx.input_size, 320);
  EXPECT_EQ(parse_detector_spec("onnx:yolo.onnx").input_size, 640);
  EXPECT_EQ(to_string(onnx), "onnx:/models/yolo.onnx@320");
  for (const char* bad : {"sift", "onnx", "onnx:", "onnx:x.onnx@33", "onnx:x.onnx@abc", "hog:file", ""}) {
    EXPECT_THROW(parse_detector_spec(bad), std::invalid_argument) << bad;
  }
}

TEST(PersonDetector, AFileThatIsNotANetworkStopsStartUpNamingIt) {
  const std::filesystem::path text = testing::scratch_path("not-a-network.onnx");
  std::ofstream(text) << "this is a shopping list, not a network\n";
  const std::string error = start_up_error("onnx:" + text.string());
  EXPECT_NE(error.find(text.string()), std::string::npos) << error;
  EXPECT_NE(error.find("not an ONNX network"), std::string::npos) << error;
  const std::string missing = start_up_error("onnx:/nonexistent/yolo.onnx");
  EXPECT_NE(missing.find("/nonexistent/yolo.onnx: no such network file"), std::string::npos) << missing;
  const std::string cascade = start_up_error("haar:" + text.string());
  EXPECT_NE(cascade.find("not a Haar or LBP cascade"), std::string::npos) << cascade;
}

TEST(PersonDetector, ANetworkWithTheWrongOutputShapeStopsStartUp) {
  const std::filesystem::path identity = write_network("identity.onnx", 64, {});
  const std::string error = start_up_error("onnx:" + identity.string() + "@64");
  EXPECT_NE(error.find("output [1, 3, 64, 64] is not a YOLO layout"), std::string::npos) << error;
}

TEST(PersonDetector, ANetworkOfYoloLayoutIsTakenAndRuns) {
  // 3 x 64 x 64 values as 192 candidates of 64 (YOLOv5: box, objectness, 59 classes) and
  // as 64 x 192 (YOLOv8: box and 60 classes along, candidates across).
  for (const std::vector<std::int64_t>& layout : {std::vector<std::int64_t>{1, 192, 64}, std::vector<std::int64_t>{1, 64, 192}}) {
    const std::filesystem::path file = write_network("yolo-layout.onnx", 64, layout);
    std::unique_ptr<PersonDetector> detector;
    ASSERT_NO_THROW(detector = make_person_detector(parse_detector_spec("onnx:" + file.string() + "@64"))) << start_up_error("onnx:" + file.string() + "@64");
    const cv::Mat frame(480, 856, CV_8UC3, cv::Scalar(90, 140, 80));
    EXPECT_NO_THROW(detector->detect(frame, HeightRange{48, 480}));
  }
}

TEST(PersonDetector, SearchesOnlyTheRegionAndTheHeightsAsked) {
  // A dark upright figure on grass: legs, body, head.
  cv::Mat frame(480, 856, CV_8UC3, cv::Scalar(80, 140, 90));
  const auto figure = [&](int x, int y, int h) {
    const int w = h / 4;
    cv::rectangle(frame, cv::Rect(x - w / 2, y + h / 8, w, 3 * h / 8), cv::Scalar(60, 40, 150), cv::FILLED);
    cv::line(frame, {x - w / 4, y + h / 2}, {x - w / 2, y + h}, cv::Scalar(40, 30, 30), w / 3);
    cv::line(frame, {x + w / 4, y + h / 2}, {x + w / 2, y + h}, cv::Scalar(40, 30, 30), w / 3);
    cv::circle(frame, {x, y + h / 16}, h / 14, cv::Scalar(120, 160, 210), cv::FILLED);
  };
  figure(200, 150, 120);
  auto detector = make_person_detector(DetectorSpec{});
  // Nothing is looked for outside the region, however strong.
  for (const PersonBox& p : detector->detect(frame, cv::Rect(500, 0, 356, 480), HeightRange{48, 480})) {
    EXPECT_GE(p.box.x, 500.0 - p.box.width);
  }
  for (const PersonBox& p : detector->detect(frame, HeightRange{300, 480})) EXPECT_GE(p.box.height, 300.0 / 1.1 - 1.0);
  EXPECT_THROW(detector->detect(cv::Mat(10, 10, CV_8UC1), HeightRange{}), std::invalid_argument);
}

TEST(DetectionScore, MatchesOneToOneAndIgnoresPeopleTooSmallToJudge) {
  const std::vector<cv::Rect2d> labelled{{100, 100, 40, 100}, {300, 100, 40, 100}, {500, 100, 15, 40}};
  // One good match, one duplicate on the same person, one false, one on the small person.
  const std::vector<cv::Rect2d> found{{102, 98, 40, 102}, {104, 100, 40, 100}, {700, 100, 40, 100}, {500, 100, 15, 40}};
  const DetectionScore s = score_frame(found, labelled);
  EXPECT_EQ(s.true_positives, 1U);
  EXPECT_EQ(s.false_positives, 2U);  // the duplicate and the false one; the small one is neither
  EXPECT_EQ(s.false_negatives, 1U);  // the second person
  EXPECT_NEAR(s.precision(), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.recall(), 0.5, 1e-9);
  EXPECT_GT(s.mean_iou(), 0.85);
  EXPECT_DOUBLE_EQ(DetectionScore{}.precision(), 1.0);
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(0, 0, 10, 10), cv::Rect2d(5, 0, 10, 10)), 50.0 / 150.0);
}

TEST(SuppressOverlaps, KeepsTheStrongestOfOverlappingBoxes) {
  const std::vector<PersonBox> boxes{{{0, 0, 40, 100}, 0.4}, {{2, 2, 40, 100}, 0.9}, {{200, 0, 40, 100}, 0.5}, {{5, 10, 20, 50}, 0.3}};
  const std::vector<PersonBox> kept = suppress_overlaps(boxes, 0.3);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_DOUBLE_EQ(kept[0].score, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].score, 0.5);
}

}  // namespace
}  // namespace cinemesh
