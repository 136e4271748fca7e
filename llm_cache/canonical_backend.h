#pragma once
// Reads the backend kind and model and the operation from the head of a canonical request
// (canonical_request in response_cache.h) without parsing the request body: the head's keys come
// first in sorted order ({"backend":{...},"format":N,"operation":"...","request":{...}}), so a SAX
// pass stops at "request". Recording a response needs these three fields; parsing a whole request
// of several kilobytes for them was most of the cost of a cache write.

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace lipbench::llm {

/// The fields of a canonical request's head that the cache records beside it.
struct CanonicalHead {
  std::string kind;       ///< backend.kind
  std::string model;      ///< backend.model
  std::string operation;  ///< "generate" or "score"
};

/// The head of a canonical request: backend.kind, backend.model and operation, all strings, in a
/// JSON object; nullopt when the text is not such an object (or is malformed before its
/// "request" key). Reads the text only up to the top-level "request" key when the head fields
/// come before it, as they do in every canonical request; otherwise the whole text.
inline std::optional<CanonicalHead> read_canonical_head(std::string_view request) {
  struct Reader : nlohmann::json_sax<nlohmann::json> {
    CanonicalHead head;
    bool has_kind = false, has_model = false, has_operation = false, stopped = false;
    bool top_is_object = false;
    int depth = 0;
    std::string top_key, backend_key;

    bool complete() const { return has_kind && has_model && has_operation; }
    bool scalar() { return true; }
    bool text(string_t& value) {
      if (depth == 1 && top_key == "operation") {
        head.operation = value;
        has_operation = true;
      } else if (depth == 2 && top_key == "backend" && backend_key == "kind") {
        head.kind = value;
        has_kind = true;
      } else if (depth == 2 && top_key == "backend" && backend_key == "model") {
        head.model = value;
        has_model = true;
      }
      return true;
    }
    bool null() override { return scalar(); }
    bool boolean(bool) override { return scalar(); }
    bool number_integer(number_integer_t) override { return scalar(); }
    bool number_unsigned(number_unsigned_t) override { return scalar(); }
    bool number_float(number_float_t, const string_t&) override { return scalar(); }
    bool string(string_t& value) override { return text(value); }
    bool binary(binary_t&) override { return scalar(); }
    bool start_object(std::size_t) override {
      if (depth == 0) top_is_object = true;
      ++depth;
      return true;
    }
    bool key(string_t& value) override {
      if (depth == 1) {
        top_key = value;
        if (value == "request" && complete()) {
          stopped = true;
          return false;
        }
      } else if (depth == 2) {
        backend_key = value;
      }
      return true;
    }
    bool end_object() override {
      --depth;
      return true;
    }
    bool start_array(std::size_t) override {
      ++depth;
      return true;
    }
    bool end_array() override {
      --depth;
      return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
      return false;
    }
  } reader;
  const bool parsed = nlohmann::json::sax_parse(request, &reader);
  if (!(parsed || reader.stopped) || !reader.top_is_object || !reader.complete()) {
    return std::nullopt;
  }
  return reader.head;
}

}  // namespace lipbench::llm
