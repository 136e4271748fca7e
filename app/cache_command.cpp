// `lipbench cache stats|export|import --cache FILE`: inspect a response cache and move it between
// machines as JSONL, so that a run recorded with a paid API can be replayed anywhere.

#include <fstream>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "llm_cache/response_cache.h"
#include "util/durations.h"
#include "util/text_file.h"

namespace lipbench::app {
namespace {

struct CacheOptions {
  std::string file;
  std::string path = "-";  // export output / import input
  bool json = false;
  bool replace = false;
};

std::shared_ptr<llm::ResponseCache> open(const std::string& file,
                                         llm::ResponseCache::OpenMode mode) {
  auto cache = llm::ResponseCache::open(file, mode);
  if (!cache) throw std::runtime_error(cache.error().message);
  return *cache;
}

void run_stats(const CacheOptions& o) {
  const auto s = open(o.file, llm::ResponseCache::OpenMode::read_only)->stats();
  if (!s) throw std::runtime_error(s.error().message);
  if (o.json) {
    nlohmann::json j = {{"file", s->path.string()},
                        {"schema_version", s->schema_version},
                        {"entries", s->entries},
                        {"entries_by_operation", s->entries_by_operation},
                        {"entries_by_model", s->entries_by_model},
                        {"tokens_in", s->tokens_in},
                        {"tokens_out", s->tokens_out},
                        {"recorded_latency_s", s->latency_s},
                        {"first_recorded", s->first_recorded},
                        {"last_recorded", s->last_recorded},
                        {"file_bytes", s->file_bytes}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("file            {}\n", s->path.string())
            << fmt::format("schema version  {}\n", s->schema_version)
            << fmt::format("entries         {}\n", s->entries);
  for (const auto& [op, n] : s->entries_by_operation) {
    std::cout << fmt::format("  {:<13} {}\n", op, n);
  }
  for (const auto& [model, n] : s->entries_by_model) {
    std::cout << fmt::format("model           {}: {}\n", model, n);
  }
  std::cout << fmt::format("tokens          {} in, {} out\n", s->tokens_in, s->tokens_out)
            << fmt::format("recorded time   {} of LLM calls\n", format_seconds(s->latency_s));
  if (s->entries > 0) {
    std::cout << fmt::format("recorded        {} to {}\n", s->first_recorded, s->last_recorded);
  }
  std::cout << fmt::format("file size       {} bytes\n", s->file_bytes);
}

void run_export(const CacheOptions& o) {
  const auto cache = open(o.file, llm::ResponseCache::OpenMode::read_only);
  llm::LlmResult<std::int64_t> n = std::int64_t{0};
  if (o.path == "-") {
    n = cache->export_jsonl(std::cout);
    std::cout.flush();
  } else {
    // An export that fails half-way leaves an earlier export of the same name as it was.
    const Status<> written = replace_file(o.path, [&](std::ostream& out) {
      n = cache->export_jsonl(out);
      if (!n) out.setstate(std::ios::failbit);
    });
    if (n && !written) throw std::runtime_error(written.error().message);
  }
  if (!n) throw std::runtime_error(n.error().message);
  std::cerr << "exported " << *n << " entries from " << o.file << "\n";
}

void run_import(const CacheOptions& o) {
  const auto cache = open(o.file, llm::ResponseCache::OpenMode::create);
  llm::LlmResult<llm::ImportSummary> r = llm::ImportSummary{};
  if (o.path == "-") {
    r = cache->import_jsonl(std::cin, o.replace);
  } else {
    std::ifstream in(o.path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + o.path);
    r = cache->import_jsonl(in, o.replace);
  }
  if (!r) throw std::runtime_error(r.error().message);
  std::cerr << "imported " << r->inserted << " of " << r->lines << " entries into " << o.file
            << (r->skipped ? fmt::format(" ({} already present, kept)", r->skipped) : "") << "\n";
}

}  // namespace

void add_cache_command(CLI::App& program) {
  CLI::App* cache =
      program.add_subcommand("cache", "Inspect, export and import an LLM response cache");
  cache->require_subcommand(1);

  auto stats = std::make_shared<CacheOptions>();
  CLI::App* s = cache->add_subcommand("stats", "Summarise a cache file");
  s->add_option("--cache", stats->file, "cache file")->required();
  s->add_flag("--json", stats->json, "print JSON");
  s->callback([stats] { run_stats(*stats); });

  auto exp = std::make_shared<CacheOptions>();
  CLI::App* e = cache->add_subcommand("export", "Write every entry as JSONL");
  e->add_option("--cache", exp->file, "cache file")->required();
  e->add_option("-o,--output", exp->path, "output file, - for standard output")
      ->capture_default_str();
  e->callback([exp] { run_export(*exp); });

  auto imp = std::make_shared<CacheOptions>();
  CLI::App* i = cache->add_subcommand("import", "Add the entries of a JSONL export");
  i->add_option("--cache", imp->file, "cache file (created when missing)")->required();
  i->add_option("-i,--input", imp->path, "input file, - for standard input")->capture_default_str();
  i->add_flag("--replace", imp->replace, "overwrite entries that are already present");
  i->callback([imp] { run_import(*imp); });
}

}  // namespace lipbench::app
