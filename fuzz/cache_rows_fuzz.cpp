// Cache rows as `lipbench cache import` reads them (the JSONL export format): import into a
// fresh cache file, then read back every imported entry and export the file again.

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fuzz/fuzz_support.h"
#include "llm_cache/response_cache.h"

namespace {

// Lines whose "key" is the SHA-256 of their "request" get past the key check; a fuzzer cannot
// forge that, so with an odd first byte every line's key is recomputed before the import.
std::string with_keys_recomputed(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
    if (row.is_object() && row.contains("request")) {
      row["key"] = lipbench::llm::request_key(
          row["request"].dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
      line = row.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text = lipbench::fuzz::text_of(data, size);
  if (size > 0 && (data[0] & 1)) text = with_keys_recomputed(text.substr(1));
  const std::filesystem::path path = lipbench::fuzz::scratch_file("", "cache.sqlite");
  std::filesystem::remove(path);
  {
    auto cache = lipbench::llm::ResponseCache::open(path);
    if (!cache) std::abort();  // a fresh file in the temporary directory always opens
    std::istringstream in(text);
    if ((*cache)->import_jsonl(in, false)) {
      std::ostringstream out;
      (void)(*cache)->export_jsonl(out);
      (void)(*cache)->stats();
    }
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return 0;
}
