// Tests of backend specs and the LanguageModelRegistry.

#include "llm/backend_factory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "llm_backends/openai_backend.h"
#include "tests/llm/test_support.h"

namespace lipbench::llm {
namespace {

TEST(BackendSpecList, SplitsAtEachKindAndKeepsOptionsWithTheirSpec) {
  const auto specs = parse_backend_spec_list(
      "reference:profile=gpt-4-0613,edge_drop=0, reference ,openai:model=x,base_url=http://h:1/v1");
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].to_string(), "reference:edge_drop=0,profile=gpt-4-0613");
  EXPECT_EQ(specs[1].to_string(), "reference");
  EXPECT_EQ(specs[2].to_string(), "openai:base_url=http://h:1/v1,model=x");
  EXPECT_THROW(parse_backend_spec_list("edge_drop=0,reference"), std::invalid_argument);
  EXPECT_THROW(parse_backend_spec_list(" , "), std::invalid_argument);
  EXPECT_THROW(parse_backend_spec_list("reference:seed=1,seed=2"), std::invalid_argument);
}

TEST(BackendSpec, ParsesKindAndOptions) {
  const auto spec = BackendSpec::parse("reference:name_noise=0.1,seed=7");
  EXPECT_EQ(spec.kind, "reference");
  EXPECT_EQ(spec.options,
            (std::map<std::string, std::string>{{"name_noise", "0.1"}, {"seed", "7"}}));
  EXPECT_EQ(BackendSpec::parse("openai").kind, "openai");
  EXPECT_TRUE(BackendSpec::parse("openai").options.empty());
  const auto url = BackendSpec::parse("openai:base_url=http://127.0.0.1:8000/v1, model=m");
  EXPECT_EQ(url.options.at("base_url"), "http://127.0.0.1:8000/v1");
  EXPECT_EQ(url.options.at("model"), "m");
  EXPECT_EQ(BackendSpec::parse(url.to_string()), url);
}

TEST(BackendSpec, RejectsMalformedSpecs) {
  EXPECT_THROW(BackendSpec::parse(""), std::invalid_argument);
  EXPECT_THROW(BackendSpec::parse(":a=1"), std::invalid_argument);
  EXPECT_THROW(BackendSpec::parse("x:flag"), std::invalid_argument);
  EXPECT_THROW(BackendSpec::parse("x:=1"), std::invalid_argument);
  EXPECT_THROW(BackendSpec::parse("x:a=1,a=2"), std::invalid_argument);
}

TEST(SpecOptions, ChecksTypesAndUnknownKeys) {
  const auto spec = BackendSpec::parse("x:rate=0.5,count=3,on=yes,bad=abc,extra=1");
  SpecOptions o(spec);
  EXPECT_DOUBLE_EQ(o.get_double("rate", 0), 0.5);
  EXPECT_EQ(o.get_int("count", 0), 3);
  EXPECT_TRUE(o.get_bool("on", false));
  EXPECT_EQ(o.get_string("missing", "fallback"), "fallback");
  EXPECT_THROW(o.get_int("bad", 0), std::invalid_argument);
  try {
    o.finish();
    FAIL() << "unknown option accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("extra"), std::string::npos);
  }
}

TEST(LanguageModelRegistry, CreatesRegisteredBackends) {
  LanguageModelRegistry registry;
  registry.register_backend("fake", "a test model", [](const BackendSpec& spec) {
    SpecOptions o(spec);
    o.finish();
    return std::make_unique<testing::FakeModel>();
  });
  register_openai_backend(registry);
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"fake", "openai"}));
  EXPECT_EQ(registry.description("fake"), "a test model");
  EXPECT_EQ(registry.create("fake")->identity().kind, "fake");
  EXPECT_THROW(registry.create("fake:x=1"), std::invalid_argument);
  EXPECT_THROW(registry.register_backend(
                   "fake", "again",
                   [](const BackendSpec&) { return std::make_unique<testing::FakeModel>(); }),
               std::invalid_argument);
}

TEST(LanguageModelRegistry, UnknownBackendIsAClearError) {
  LanguageModelRegistry registry;
  register_openai_backend(registry);
  try {
    registry.create("reference");
    FAIL() << "unknown backend accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown LLM backend 'reference'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("openai"), std::string::npos);
  }
}

TEST(LanguageModelRegistry, OpenAIBackendFromSpec) {
  LanguageModelRegistry registry;
  register_openai_backend(registry);
  ::setenv("LIPBENCH_TEST_KEY", "sk-factory-secret-123456", 1);
  auto model = registry.create(
      "openai:model=m,base_url=http://127.0.0.1:9/v1/"
      ",api_key_env=LIPBENCH_TEST_KEY,score=prompt_logprobs");
  const auto id = model->identity();
  EXPECT_EQ(id.kind, "openai");
  EXPECT_EQ(id.base_url, "http://127.0.0.1:9/v1");
  EXPECT_EQ(id.model, "m");
  EXPECT_EQ(id.settings.at("score_method"), "prompt_logprobs");
  for (const auto& [k, v] : id.settings) EXPECT_EQ(v.find("secret"), std::string::npos);
  EXPECT_TRUE(model->capabilities().score_is_log_probability);
  EXPECT_FALSE(registry.create("openai:model=m,score=generate_match")
                   ->capabilities()
                   .score_is_log_probability);
  EXPECT_THROW(registry.create("openai"), std::invalid_argument);  // no model
  EXPECT_THROW(registry.create("openai:model=m,score=guess"), std::invalid_argument);
  EXPECT_THROW(registry.create("openai:model=m,base_url=ftp://x"), std::invalid_argument);
  EXPECT_THROW(registry.create("openai:model=m,api_key_env=LIPBENCH_UNSET_VARIABLE_XYZ"),
               std::invalid_argument);
  EXPECT_THROW(registry.create("openai:model=m,concurrency=0"), std::invalid_argument);
  ::unsetenv("LIPBENCH_TEST_KEY");
}

}  // namespace
}  // namespace lipbench::llm
