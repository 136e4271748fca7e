// Tests of the fidelity to the paper (metrics/fidelity.h): RMSE over the published cells and the
// row groups whose best method is the paper's.

#include "metrics/fidelity.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lipbench {
namespace {

PaperTables paper() {
  const nlohmann::json doc = {
      {"citation", "test"},
      {"tables",
       {{"II",
         {{"rows",
           {{"G1",
             {{"lip-llm", {{"A", {{"success_rate", 0.9}, {"spl", 0.8}, {"time_s", 20.0}}}}},
              {"roco", {{"A", {{"success_rate", 0.5}, {"spl", 0.4}, {"time_s", 30.0}}}}}}},
            {"G2",
             {{"lip-llm", {{"A", {{"success_rate", 0.4}, {"spl", 0.4}, {"time_s", 20.0}}}}},
              {"roco", {{"A", {{"success_rate", 0.6}, {"spl", 0.5}, {"time_s", 30.0}}}}}}}}}}}}}};
  auto parsed = PaperTables::parse(doc, "test");
  EXPECT_TRUE(parsed.ok()) << parsed.error().message;
  return *parsed;
}

nlohmann::json cell(const std::string& row, const std::string& method, double success, double spl) {
  return {{"row", row}, {"env", "A"}, {"method", method}, {"success_rate", success}, {"spl", spl}};
}

TEST(Fidelity, RmseOverPublishedCellsAndBestMethodMatches) {
  const nlohmann::json tables = {
      {"tables",
       {{{"id", "II"},
         {"rows", {"G1", "G2"}},
         {"envs", {"A"}},
         {"cells",
          {cell("G1", "lip-llm", 1.0, 0.8), cell("G1", "roco", 0.5, 0.4),
           cell("G2", "lip-llm", 0.6, 0.4), cell("G2", "roco", 0.5, 0.5)}}}}}};
  const auto fidelity = table_fidelity(tables, paper());
  ASSERT_EQ(fidelity.size(), 1u);
  EXPECT_EQ(fidelity[0].cells, 4);
  // Success errors 0.1, 0, 0.2, 0.1; SPL errors all 0.
  EXPECT_NEAR(fidelity[0].success_rmse, std::sqrt((0.01 + 0.04 + 0.01) / 4), 1e-12);
  EXPECT_NEAR(fidelity[0].spl_rmse, 0.0, 1e-12);
  EXPECT_EQ(fidelity[0].row_groups, 2);
  EXPECT_EQ(fidelity[0].best_matches, 1) << "G1: LiP-LLM as in the paper; G2: not RoCo";
  const std::string markdown = render_fidelity_markdown({{"this run", fidelity}});
  EXPECT_NE(markdown.find("1 of 2"), std::string::npos) << markdown;
}

TEST(Fidelity, RowGroupWithAMissingMethodIsNotCounted) {
  const nlohmann::json tables = {{"tables",
                                  {{{"id", "II"},
                                    {"rows", {"G1"}},
                                    {"envs", {"A"}},
                                    {"cells", {cell("G1", "lip-llm", 0.9, 0.8)}}}}}};
  const auto fidelity = table_fidelity(tables, paper());
  ASSERT_EQ(fidelity.size(), 1u);
  EXPECT_EQ(fidelity[0].cells, 1);
  EXPECT_EQ(fidelity[0].row_groups, 0);
}

}  // namespace
}  // namespace lipbench
