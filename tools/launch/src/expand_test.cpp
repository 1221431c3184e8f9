#include "flydar/launch/expand.hpp"

#include <gtest/gtest.h>

#include <map>

namespace flydar::launch {
namespace {

Lookup table(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](std::string_view name) -> std::optional<std::string> {
    auto it = vars.find(std::string(name));
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

TEST(Expand, ReplacesVariablesAndKeepsOtherText) {
  const auto l = table({{"A", "alpha"}, {"B_2", "beta"}});
  EXPECT_EQ(expand("x ${A}/${B_2} y", l), "x alpha/beta y");
  EXPECT_EQ(expand("no variables here", l), "no variables here");
  EXPECT_EQ(expand("", l), "");
}

TEST(Expand, DefaultsApplyWhenUnsetOrEmpty) {
  const auto l = table({{"SET", "v"}, {"EMPTY", ""}, {"PORT", "9"}});
  EXPECT_EQ(expand("${SET:-d}", l), "v");
  EXPECT_EQ(expand("${EMPTY:-d}", l), "d");
  EXPECT_EQ(expand("${UNSET:-11811}", l), "11811");
  EXPECT_EQ(expand("${UNSET:-}", l), "");
  EXPECT_EQ(expand("${UNSET:-port ${PORT}}", l), "port 9");
  EXPECT_EQ(expand("${UNSET:-${ALSO_UNSET:-deep}}", l), "deep");
}

TEST(Expand, DollarEscapesAndLoneDollars) {
  const auto l = table({{"A", "a"}});
  EXPECT_EQ(expand("$${A}", l), "${A}");
  EXPECT_EQ(expand("cost $5 and $", l), "cost $5 and $");
  EXPECT_EQ(expand("$A", l), "$A");
}

TEST(Expand, ValuesAreNotExpandedAgain) {
  const auto l = table({{"A", "${B}"}, {"B", "b"}});
  EXPECT_EQ(expand("${A}", l), "${B}");
}

TEST(Expand, ErrorsNameTheProblem) {
  const auto l = table({});
  try {
    expand("file://${FLYDAR_SECURITY_DIR}/x", l);
    FAIL() << "expected ExpandError";
  } catch (const ExpandError& e) {
    EXPECT_NE(std::string(e.what()).find("FLYDAR_SECURITY_DIR"), std::string::npos) << e.what();
  }
  EXPECT_THROW(expand("${A", l), ExpandError);
  EXPECT_THROW(expand("${}", l), ExpandError);
  EXPECT_THROW(expand("${1A}", l), ExpandError);
  EXPECT_THROW(expand("${A-b}", l), ExpandError);
  EXPECT_THROW(expand("${UNSET:-${B}", l), ExpandError);
}

TEST(Expand, XmlCommentsAreLeftAlone) {
  const auto l = table({{"ADDR", "10.77.0.1"}});
  EXPECT_EQ(expand_xml("<!-- set ${ADDR} or ${UNSET} -->\n<a>${ADDR}</a><!--${X}--><b>${UNSET:-1}</b>", l),
            "<!-- set ${ADDR} or ${UNSET} -->\n<a>10.77.0.1</a><!--${X}--><b>1</b>");
  EXPECT_EQ(expand_xml("<a>${ADDR}</a><!-- unterminated ${X}", l), "<a>10.77.0.1</a><!-- unterminated ${X}");
  EXPECT_THROW(expand_xml("<!-- ok --><a>${UNSET}</a>", l), ExpandError);
}

TEST(Expand, EnvironmentLookupSeesTheProcessEnvironment) {
  ::setenv("FLYDAR_EXPAND_TEST", "42", 1);
  EXPECT_EQ(environment_lookup("FLYDAR_EXPAND_TEST").value_or(""), "42");
  ::unsetenv("FLYDAR_EXPAND_TEST");
  EXPECT_FALSE(environment_lookup("FLYDAR_EXPAND_TEST").has_value());
}

}  // namespace
}  // namespace flydar::launch
