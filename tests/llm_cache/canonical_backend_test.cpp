// Reading the head of a canonical request (backend kind and model, operation) without parsing
// its body, as the response cache does for every entry it records.

#include "llm_cache/canonical_backend.h"

#include <gtest/gtest.h>

#include "llm_cache/response_cache.h"

namespace lipbench::llm {
namespace {

ModelIdentity identity() {
  return {"reference", "", "reference", {{"kind", "not this one"}, {"seed", "0"}}, "reference-1"};
}

TEST(CanonicalHead, ReadsKindModelAndOperationOfGenerateAndScoreRequests) {
  GenerateRequest generate;
  generate.prompt = "a prompt with \"quotes\", {braces} and\na line break";
  auto head = read_canonical_head(canonical_request(identity(), generate));
  ASSERT_TRUE(head);
  EXPECT_EQ(head->kind, "reference");
  EXPECT_EQ(head->model, "reference");
  EXPECT_EQ(head->operation, "generate");
  const ScoreRequest score{"prompt", {" a", " b"}};
  head = read_canonical_head(canonical_request(identity(), score));
  ASSERT_TRUE(head);
  EXPECT_EQ(head->operation, "score");
}

TEST(CanonicalHead, StopsBeforeTheRequestBody) {
  // A body that is not JSON at all is never read.
  auto head = read_canonical_head(
      R"({"backend":{"kind":"openai","model":"gpt-4"},"format":2,"operation":"score","request":{)"
      "this is not json");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->kind, "openai");
  EXPECT_EQ(head->model, "gpt-4");
}

TEST(CanonicalHead, ReadsHeadFieldsInAnyOrderAndAtTheRightDepthOnly) {
  auto head = read_canonical_head(
      R"({"request":{"kind":"x"},"operation":"generate","backend":{"settings":{"model":"y"},)"
      R"("model":"m","kind":"k"}})");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->kind, "k");
  EXPECT_EQ(head->model, "m");
  EXPECT_EQ(head->operation, "generate");
}

TEST(CanonicalHead, RejectsTextsThatAreNotCanonicalRequests) {
  EXPECT_FALSE(read_canonical_head(""));
  EXPECT_FALSE(read_canonical_head("[1, 2]"));
  EXPECT_FALSE(read_canonical_head(R"({"backend":{"kind":"k"},"operation":"score"})"));
  EXPECT_FALSE(read_canonical_head(R"({"backend":"k","operation":"score"})"));
  EXPECT_FALSE(read_canonical_head(R"({"backend":{"kind":"k","model":1},"operation":"score"})"));
  EXPECT_FALSE(read_canonical_head(R"({"backend":{"kind":"k","model":"m"},"operation":)"));
}

}  // namespace
}  // namespace lipbench::llm
