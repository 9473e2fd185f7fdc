// Status codes: each factory gives its code, Error(message) stays an invalid argument
// (the callers written before codes existed), and StatusOr carries the code through.
#include "constraint/status.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace constraint {
namespace {

TEST(StatusTest, EachFactoryGivesItsCode) {
  EXPECT_TRUE(Status::Ok().ok());
  EXPECT_EQ(Status::Ok().code(), StatusCode::kOk);
  EXPECT_EQ(Status::Ok().message(), "");
  const struct {
    Status status;
    StatusCode code;
  } cases[] = {
      {Status::Error("f.json: sigma: must be > 0"), StatusCode::kInvalidArgument},
      {Status::NotFound("no body named 'x'"), StatusCode::kNotFound},
      {Status::BadState("solve first"), StatusCode::kFailedPrecondition},
      {Status::Cancelled("cancelled"), StatusCode::kCancelled},
      {Status::Internal("broken"), StatusCode::kInternal},
      {Status::Error(StatusCode::kNotFound, "no mode 3"), StatusCode::kNotFound},
  };
  for (const auto& c : cases) {
    EXPECT_FALSE(c.status.ok()) << c.status.message();
    EXPECT_EQ(c.status.code(), c.code) << c.status.message();
    EXPECT_FALSE(c.status.message().empty());
  }
  EXPECT_EQ(Status::NotFound("no body named 'x'").message(), "no body named 'x'");
}

TEST(StatusTest, AnErrorNeedsAnErrorCode) {
  EXPECT_THROW(Status::Error(StatusCode::kOk, "fine"), std::invalid_argument);
}

TEST(StatusTest, StatusOrKeepsTheCode) {
  const StatusOr<int> missing = Status::NotFound("no joint variable named 'Z.theta'");
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  const StatusOr<int> value = 3;
  EXPECT_EQ(value.status().code(), StatusCode::kOk);
}

}  // namespace
}  // namespace constraint
