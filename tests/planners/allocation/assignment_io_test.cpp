#include <gtest/gtest.h>

#include <string>

#include "planners/allocation/assignment_io.h"

namespace lipbench::allocation {
namespace {

std::string error_of(std::string_view text) {
  const Result<AssignmentProblem> problem = parse_assignment_problem(text, "in.json");
  return problem.ok() ? "" : problem.error().message;
}

TEST(ParseAssignmentProblem, ReadsRowsAsRobots) {
  const Result<AssignmentProblem> problem =
      parse_assignment_problem(R"({"weights": [[0.5, 1, 0], [2, 0.25, 3]]})", "in.json");
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  EXPECT_EQ(problem->robots(), 2u);
  EXPECT_EQ(problem->skills(), 3u);
  EXPECT_EQ(problem->weight(1, 2), 3.0);
  EXPECT_FALSE(problem->executable(0, 2));
}

TEST(ParseAssignmentProblem, ForbiddenPairsBecomeNonExecutable) {
  const Result<AssignmentProblem> problem = parse_assignment_problem(
      R"({"weights": [[1, 2], [3, 4]], "forbidden": [[false, true], [1, 0]]})", "in.json");
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  EXPECT_TRUE(problem->executable(0, 0));
  EXPECT_FALSE(problem->executable(0, 1));
  EXPECT_FALSE(problem->executable(1, 0));
  EXPECT_EQ(problem->weight(1, 1), 4.0);
}

TEST(ParseAssignmentProblem, AcceptsEmptyMatrices) {
  const Result<AssignmentProblem> none = parse_assignment_problem(R"({"weights": []})", "x");
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->robots(), 0u);
  const Result<AssignmentProblem> no_skills =
      parse_assignment_problem(R"({"weights": [[], []]})", "x");
  ASSERT_TRUE(no_skills.ok());
  EXPECT_EQ(no_skills->robots(), 2u);
  EXPECT_EQ(no_skills->skills(), 0u);
}

TEST(ParseAssignmentProblem, NonRectangularRowsNameTheRow) {
  EXPECT_EQ(error_of(R"({"weights": [[1, 2], [3]]})"),
            "in.json: weights[1] has 1 entries but weights[0] has 2 (every row must have one "
            "entry per skill)");
}

TEST(ParseAssignmentProblem, NegativeWeightNamesTheEntry) {
  EXPECT_EQ(error_of(R"({"weights": [[1, 2], [3, -0.5]]})"),
            "in.json: weights[1][1] is negative (-0.5); weights must be >= 0");
}

TEST(ParseAssignmentProblem, NanAndInfinityAreClearErrors) {
  const std::string nan = error_of(R"({"weights": [[1, NaN]]})");
  EXPECT_NE(nan.find("in.json: invalid JSON"), std::string::npos) << nan;
  EXPECT_NE(nan.find("NaN is not a valid weight"), std::string::npos) << nan;
  const std::string infinity = error_of(R"({"weights": [[Infinity, 1]]})");
  EXPECT_NE(infinity.find("infinite weights are not allowed"), std::string::npos) << infinity;
  const std::string overflow = error_of(R"({"weights": [[1e400, 1]]})");
  EXPECT_NE(overflow.find("number overflow"), std::string::npos) << overflow;
  EXPECT_NE(overflow.find("finite"), std::string::npos) << overflow;
}

TEST(ParseAssignmentProblem, WeightsWhoseSumCouldOverflowAreRefused) {
  const std::string overflow = error_of(R"({"weights": [[1.7e308, 0], [0, 1.7e308]]})");
  EXPECT_NE(overflow.find("in.json: the weights are too large"), std::string::npos) << overflow;
  EXPECT_NE(overflow.find("scale the weights down"), std::string::npos) << overflow;
  // One huge weight per column and row sums that stay finite are fine.
  EXPECT_TRUE(parse_assignment_problem(R"({"weights": [[1.7e308, 0], [0, 1e300]]})", "in.json"));
}

TEST(ParseAssignmentProblem, NonNumbersAndMissingOrUnknownFieldsAreErrors) {
  EXPECT_EQ(error_of(R"({"weights": [[1, "a"]]})"),
            "in.json: weights[0][1] must be a number, got \"a\"");
  EXPECT_EQ(error_of(R"({"weight": [[1]]})"),
            "in.json: unknown field \"weight\" (expected \"weights\" and optionally "
            "\"forbidden\")");
  EXPECT_EQ(error_of(R"({})"), "in.json: missing field \"weights\"");
  EXPECT_EQ(error_of(R"([[1]])"), "in.json: expected a JSON object with a \"weights\" field");
  EXPECT_EQ(error_of(R"({"weights": [1, 2]})"),
            "in.json: weights[0] must be an array (one entry per skill)");
  EXPECT_EQ(error_of(R"({"weights": 3})"),
            "in.json: field \"weights\" must be an array of rows (one per robot)");
  EXPECT_NE(error_of("{\"weights\": [[1]]").find("in.json: invalid JSON"), std::string::npos);
}

TEST(ParseAssignmentProblem, ForbiddenMustHaveTheShapeOfWeights) {
  EXPECT_EQ(error_of(R"({"weights": [[1, 2]], "forbidden": [[true], [false]]})"),
            "in.json: field \"forbidden\" has 2 rows but \"weights\" has 1");
  EXPECT_EQ(error_of(R"({"weights": [[1, 2]], "forbidden": [[true]]})"),
            "in.json: forbidden[0] has 1 entries but weights[0] has 2 (every row must have one "
            "entry per skill)");
  EXPECT_EQ(error_of(R"({"weights": [[1, 2]], "forbidden": [[true, 2]]})"),
            "in.json: forbidden[0][1] must be true or false (or 0 or 1), got 2");
}

TEST(AssignmentToJson, WritesPairsObjectiveSolverAndTime) {
  const Assignment assignment{{{0, 2}, {1, 0}}, 1.5};
  const nlohmann::ordered_json document = assignment_to_json(assignment, "sap", 0.125);
  EXPECT_EQ(document.dump(),
            R"({"assignment":[[0,2],[1,0]],"objective":1.5,"solver":"sap","solve_ms":0.125})");
}

}  // namespace
}  // namespace lipbench::allocation
