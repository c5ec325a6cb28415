// The annotate API's bodies without a server: what parses, what is refused and why, and that
// a refused edit changes nothing.

#include "mvtrack/ui/annotate_requests.h"

#include <gtest/gtest.h>

#include "mvtrack/ui/json_util.h"

namespace mvtrack {
namespace {

TEST(AnnotateRequests, ParsesPointEditsAndRefusesMalformedOnes) {
  const PointEdit placed = ParsePointEdit(ParseJsonBody(
      R"({"camera": "back", "group": "table", "point": "ul", "state": "placed", "pixel": [10.5, 20.25], "review": true})"));
  EXPECT_EQ(placed.camera, "back");
  EXPECT_EQ(placed.state, PointState::kPlaced);
  ASSERT_TRUE(placed.pixel);
  EXPECT_EQ(*placed.pixel, Eigen::Vector2d(10.5, 20.25));
  EXPECT_TRUE(placed.review);
  const PointEdit todo = ParsePointEdit(Json{{"camera", "c"}, {"group", "g"}, {"point", "p"}, {"state", "todo"},
                                             {"pixel", {1, 2}}});
  EXPECT_FALSE(todo.pixel);  // only a placed point keeps a pixel
  EXPECT_FALSE(todo.review);

  const std::pair<const char*, const char*> bad[] = {
      {R"([1, 2])", "request body: expected an object"},
      {R"({"group": "g", "point": "p", "state": "todo"})", "camera: missing"},
      {R"({"camera": 3, "group": "g", "point": "p", "state": "todo"})", "camera: expected a string"},
      {R"({"camera": "c", "group": "g", "point": "p", "state": "lost"})",
       "state: expected \"todo\", \"placed\" or \"invisible\", got \"lost\""},
      {R"({"camera": "c", "group": "g", "point": "p", "state": "placed"})", "pixel: missing"},
      {R"({"camera": "c", "group": "g", "point": "p", "state": "placed", "pixel": null})",
       "pixel: a placed point needs [u, v]"},
      {R"({"camera": "c", "group": "g", "point": "p", "state": "placed", "pixel": [1, 2, 3]})",
       "pixel: expected a pair of finite numbers or null"},
      {R"({"camera": "c", "group": "g", "point": "p", "state": "todo", "review": "yes"})",
       "review: expected true or false"},
  };
  for (const auto& [body, message] : bad) {
    try {
      ParsePointEdit(ParseJsonBody(body));
      ADD_FAILURE() << body << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message) << body;
    }
  }
  EXPECT_THROW(ParseJsonBody("{\"a\": 1"), InputError);
  // A number beyond double is nlohmann's out_of_range, not a parse_error: still bad input (it
  // was a 500 before).
  try {
    ParseJsonBody(R"({"pixel": [1e400, 2]})");
    ADD_FAILURE() << "1e400 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("request body is not valid JSON: [json.exception.out_of_range.406]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseJsonBody("\"\xFF\""), InputError);
  EXPECT_THROW(ParseCameraSkip(Json{{"camera", "c"}, {"skipped", 1}}), InputError);
  EXPECT_TRUE(ParseCameraSkip(Json{{"camera", "c"}, {"skipped", true}}).skipped);
}

TEST(AnnotateRequests, AppliesEditsToTheNamedCameraOnlyInsideItsImage) {
  std::vector<SessionCamera> cameras = NewSessionCameras(BuiltinTsdConfig().scene);
  ASSERT_EQ(cameras.size(), 6u);
  ASSERT_EQ(cameras[2].name, "back");
  EXPECT_EQ(cameras[2].points.size(), 9u);
  PointEdit edit{"back", "table", "ur", PointState::kPlaced, Eigen::Vector2d(1280.0, 0.0), true};
  SessionCamera& back = ApplyPointEdit(cameras, edit);
  EXPECT_EQ(&back, &cameras[2]);
  EXPECT_EQ(back.points[1].state, PointState::kPlaced);
  EXPECT_EQ(*back.points[1].pixel, Eigen::Vector2d(1280.0, 0.0));  // the image edge is inside
  EXPECT_TRUE(back.points[1].review);

  const std::vector<SessionCamera> before = cameras;
  edit.pixel = Eigen::Vector2d(1280.01, 5.0);
  try {
    ApplyPointEdit(cameras, edit);
    ADD_FAILURE() << "a pixel outside the image was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "pixel: (1280.0, 5.0) is outside the 1280x720 image");
  }
  edit.pixel = Eigen::Vector2d(3.0, -0.5);
  EXPECT_THROW(ApplyPointEdit(cameras, edit), InputError);
  for (const char* camera : {"nowhere", "../back", "", "BACK"})
    EXPECT_THROW(ApplyPointEdit(cameras, {camera, "table", "ul", PointState::kTodo, std::nullopt, false}),
                 NotFoundError);
  EXPECT_THROW(ApplyPointEdit(cameras, {"back", "sofa", "ul", PointState::kTodo, std::nullopt, false}), NotFoundError);
  EXPECT_THROW(ApplyCameraSkip(cameras, {"nowhere", true}), NotFoundError);
  EXPECT_EQ(cameras[2].points[1].pixel, before[2].points[1].pixel);  // refused edits changed nothing

  ApplyPointEdit(cameras, {"back", "table", "ur", PointState::kInvisible, std::nullopt, true});
  EXPECT_FALSE(cameras[2].points[1].pixel);
  EXPECT_FALSE(cameras[2].points[1].review);  // review needs a pixel
  EXPECT_TRUE(ApplyCameraSkip(cameras, {"front", true}).skipped);
  EXPECT_TRUE(cameras[5].skipped);
}

}  // namespace
}  // namespace mvtrack
