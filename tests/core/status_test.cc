// Tests of hotrack/status.h: Status, Expected<T> and HOTRACK_RETURN_IF_ERROR.
#include <gtest/gtest.h>
#include <hotrack/status.h>

#include <csignal>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

using hotrack::Expected;
using hotrack::Status;
using hotrack::StatusCode;

TEST(Status, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.message(), "");
  EXPECT_EQ(s.toString(), "ok");
  EXPECT_TRUE(Status::okStatus().ok());
  EXPECT_EQ(Status::okStatus().code(), StatusCode::kOk);
}

TEST(Status, CodeNames) {
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kOk), "ok");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kInvalidArgument), "invalid argument");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kNotFound), "not found");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kIoError), "i/o error");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kParseError), "parse error");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kUnsupported), "unsupported");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kFailedPrecondition), "failed precondition");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kEndOfStream), "end of stream");
  EXPECT_STREQ(hotrack::statusCodeName(StatusCode::kInternal), "internal error");
}

TEST(Status, CodeNameOfAnOutOfRangeValueIsNotEmpty) {
  const char* name = hotrack::statusCodeName(static_cast<StatusCode>(1000));
  ASSERT_NE(name, nullptr);
  EXPECT_STREQ(name, "unknown status code");
}

TEST(Status, ShortConstructorsSetCodeAndMessage) {
  struct Case {
    Status status;
    StatusCode code;
  };
  const std::vector<Case> cases = {
      {hotrack::invalidArgument("m1"), StatusCode::kInvalidArgument},
      {hotrack::notFound("m2"), StatusCode::kNotFound},
      {hotrack::ioError("m3"), StatusCode::kIoError},
      {hotrack::parseError("m4"), StatusCode::kParseError},
      {hotrack::endOfStream("m5"), StatusCode::kEndOfStream},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_FALSE(cases[i].status.ok());
    EXPECT_EQ(cases[i].status.code(), cases[i].code);
    EXPECT_EQ(cases[i].status.message(), "m" + std::to_string(i + 1));
  }
}

TEST(Status, ExplicitConstructor) {
  const Status s(StatusCode::kUnsupported, "no CUDA in this build");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kUnsupported);
  EXPECT_EQ(s.message(), "no CUDA in this build");
}

TEST(Status, ToStringIsCodeNameColonMessage) {
  EXPECT_EQ(hotrack::invalidArgument("camera.fx = -3: must be > 0").toString(),
            "invalid argument: camera.fx = -3: must be > 0");
  EXPECT_EQ(hotrack::ioError("cannot open x.png").toString(), "i/o error: cannot open x.png");
  EXPECT_EQ(Status(StatusCode::kInternal, "oops").toString(), "internal error: oops");
  EXPECT_EQ(hotrack::endOfStream("").toString(), "end of stream: ");
}

TEST(Status, OkCodeWithMessageDropsTheMessage) {
  const Status s(StatusCode::kOk, "this should vanish");
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.message(), "");
  EXPECT_EQ(s.toString(), "ok");
}

TEST(Status, WithContextPrefixesTheMessage) {
  const Status inner = hotrack::parseError("line 3: bad number");
  const Status outer = inner.withContext("depth/000007.png");
  EXPECT_EQ(outer.code(), StatusCode::kParseError);
  EXPECT_EQ(outer.message(), "depth/000007.png: line 3: bad number");
  EXPECT_EQ(outer.toString(), "parse error: depth/000007.png: line 3: bad number");
  // The original is unchanged.
  EXPECT_EQ(inner.message(), "line 3: bad number");
  // Nesting puts the outermost context first.
  EXPECT_EQ(outer.withContext("seq01").message(), "seq01: depth/000007.png: line 3: bad number");
}

TEST(Status, WithContextKeepsOkOk) {
  const Status s = Status().withContext("somewhere");
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.message(), "");
  EXPECT_EQ(s.toString(), "ok");
}

TEST(Expected, HoldsAValue) {
  Expected<int> e(42);
  EXPECT_TRUE(e.ok());
  EXPECT_TRUE(static_cast<bool>(e));
  EXPECT_TRUE(e.status().ok());
  EXPECT_EQ(e.value(), 42);
  EXPECT_EQ(*e, 42);
  EXPECT_EQ(e.valueOr(7), 42);
  e.value() = 43;
  EXPECT_EQ(*e, 43);
}

TEST(Expected, HoldsAnError) {
  const Expected<int> e = hotrack::notFound("no such key 'fx'");
  EXPECT_FALSE(e.ok());
  EXPECT_FALSE(static_cast<bool>(e));
  EXPECT_EQ(e.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(e.status().message(), "no such key 'fx'");
  EXPECT_EQ(e.valueOr(7), 7);
}

TEST(Expected, ArrowAndMoveOut) {
  Expected<std::string> e(std::string("hello"));
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->size(), 5u);
  const std::string moved = std::move(e).value();
  EXPECT_EQ(moved, "hello");

  Expected<std::unique_ptr<int>> p(std::make_unique<int>(5));
  ASSERT_TRUE(p.ok());
  std::unique_ptr<int> owned = std::move(p).value();
  ASSERT_NE(owned, nullptr);
  EXPECT_EQ(*owned, 5);
}

// std::move(*Tracker::create(o)) must move the value out: the rvalue overloads give T&&.
static_assert(std::is_same_v<decltype(*std::declval<Expected<std::unique_ptr<int>>>()),
                             std::unique_ptr<int>&&>);
static_assert(std::is_same_v<decltype(std::declval<Expected<std::unique_ptr<int>>>().value()),
                             std::unique_ptr<int>&&>);
static_assert(std::is_same_v<decltype(*std::declval<Expected<std::unique_ptr<int>>&>()),
                             std::unique_ptr<int>&>);
static_assert(std::is_same_v<decltype(*std::declval<const Expected<std::unique_ptr<int>>&>()),
                             const std::unique_ptr<int>&>);
static_assert(std::is_same_v<decltype(*std::declval<const Expected<std::unique_ptr<int>>>()),
                             const std::unique_ptr<int>&&>);

Expected<std::unique_ptr<int>> makeOwned(int v) { return std::make_unique<int>(v); }

TEST(Expected, RvalueDereferenceMovesOutAMoveOnlyValue) {
  Expected<std::unique_ptr<int>> p(std::make_unique<int>(7));
  ASSERT_TRUE(p.ok());
  std::unique_ptr<int> owned = std::move(*p);  // did not compile without operator*() &&
  ASSERT_NE(owned, nullptr);
  EXPECT_EQ(*owned, 7);
  EXPECT_EQ(*p, nullptr);  // moved from: the Expected still holds the (empty) value
  EXPECT_TRUE(p.ok());

  // Straight from a call, as in std::move(*Tracker::create(options)).
  std::unique_ptr<int> direct = *makeOwned(8);
  ASSERT_NE(direct, nullptr);
  EXPECT_EQ(*direct, 8);
  std::unique_ptr<int> moved = std::move(*makeOwned(9));
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(*moved, 9);
}

TEST(Expected, RvalueValueOrMovesOut) {
  std::unique_ptr<int> got = makeOwned(3).valueOr(nullptr);
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(*got, 3);
  Expected<std::unique_ptr<int>> bad = hotrack::notFound("none");
  EXPECT_EQ(std::move(bad).valueOr(nullptr), nullptr);
}

// Reading the value of an error is a defined failure in every build type (Release included,
// where it used to dereference an empty std::optional): the status on stderr, then abort.
TEST(ExpectedDeathTest, ReadingTheValueOfAnErrorAbortsWithTheStatus) {
  const char* expected = "hotrack: Expected<T> accessed without a value: not found: no key 'fx'";
  Expected<std::string> e = hotrack::notFound("no key 'fx'");
  const Expected<std::string>& c = e;
  EXPECT_DEATH((void)*e, expected);
  EXPECT_DEATH((void)*c, expected);
  EXPECT_DEATH((void)e->size(), expected);
  EXPECT_DEATH((void)c->size(), expected);
  EXPECT_DEATH((void)e.value(), expected);
  EXPECT_DEATH((void)c.value(), expected);
  EXPECT_DEATH((void)std::string(std::move(e).value()), expected);
  EXPECT_DEATH((void)std::string(*std::move(e)), expected);
  Expected<std::unique_ptr<int>> p = hotrack::ioError("cannot read");
  EXPECT_DEATH((void)std::unique_ptr<int>(std::move(*p)),
               "accessed without a value: i/o error: cannot read");
  // What an abort looks like to the process: SIGABRT.
  EXPECT_EXIT((void)*e, testing::KilledBySignal(SIGABRT), "without a value");
}

TEST(Expected, ValueOrOnStrings) {
  const Expected<std::string> good(std::string("value"));
  const Expected<std::string> bad = hotrack::ioError("x");
  EXPECT_EQ(good.valueOr("fallback"), "value");
  EXPECT_EQ(bad.valueOr("fallback"), "fallback");
}

TEST(Expected, FromOkStatusBecomesInternalError) {
  const Expected<int> e = Status();
  EXPECT_FALSE(e.ok());
  EXPECT_FALSE(e.status().ok());
  EXPECT_EQ(e.status().code(), StatusCode::kInternal);
  EXPECT_FALSE(e.status().message().empty());
  EXPECT_EQ(e.valueOr(-1), -1);

  const Expected<std::string> s = Status(StatusCode::kOk, "ignored");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInternal);
}

// --- HOTRACK_RETURN_IF_ERROR -------------------------------------------------------------

int g_steps = 0;

Status step(Status result) {
  ++g_steps;
  return result;
}

Status twoSteps(Status first, Status second) {
  HOTRACK_RETURN_IF_ERROR(step(first));
  HOTRACK_RETURN_IF_ERROR(step(second));
  return hotrack::invalidArgument("reached the end");
}

TEST(ReturnIfError, ReturnsEarlyOnError) {
  g_steps = 0;
  const Status s = twoSteps(hotrack::ioError("first failed"), Status());
  EXPECT_EQ(g_steps, 1);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message(), "first failed");

  g_steps = 0;
  const Status t = twoSteps(Status(), hotrack::parseError("second failed"));
  EXPECT_EQ(g_steps, 2);
  EXPECT_EQ(t.code(), StatusCode::kParseError);
  EXPECT_EQ(t.message(), "second failed");
}

TEST(ReturnIfError, ContinuesOnOk) {
  g_steps = 0;
  const Status s = twoSteps(Status(), Status());
  EXPECT_EQ(g_steps, 2);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "reached the end");
}

Expected<int> parsePositive(Status check, int value) {
  HOTRACK_RETURN_IF_ERROR(check);
  return value;
}

TEST(ReturnIfError, WorksInAFunctionReturningExpected) {
  const Expected<int> bad = parsePositive(hotrack::invalidArgument("negative"), 3);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "negative");

  const Expected<int> good = parsePositive(Status(), 3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
}

TEST(ReturnIfError, EvaluatesTheExpressionOnce) {
  g_steps = 0;
  const Status s = [] {
    HOTRACK_RETURN_IF_ERROR(step(Status()));
    return Status();
  }();
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(g_steps, 1);
}

}  // namespace
