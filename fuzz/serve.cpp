// Fuzz target: a client's byte stream to `ethos serve`, answered by an ethos::Session over the
// facility policy (ethos/service.hpp), cut into lines as the server's transports cut it. Every
// answer must be one line of JSON: a JSON-RPC 2.0 response (or a batch of them) with exactly one
// of "result" and "error", an error's code one of the protocol's, and nothing answered for a
// blank line. `reload` is left out: it reads the policy from disk, the rest of the protocol never.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common.hpp"
#include "ethos/service.hpp"

namespace {

using namespace ethos;
using nlohmann::json;

Session& session() {
    static const Service service = [] {
        ServiceOptions options;
        options.policies = {fuzz::source_dir() / "policies" / "facility.policy"};
        options.max_line_bytes = 1 << 16;
        Loaded<Service> s = Service::start(options);
        if (!s) fuzz::finding("the facility policy does not load", s.text());
        return *s.value;
    }();
    static Session one(service);
    return one;
}

void check_response(const json& r, std::string_view line) {
    if (!r.is_object() || r.value("jsonrpc", "") != "2.0" || !r.contains("id"))
        fuzz::finding("an answer is not a JSON-RPC 2.0 response", std::string(line));
    if (r.contains("result") == r.contains("error")) fuzz::finding("an answer has not exactly one of result and error", std::string(line));
    if (r.contains("error")) {
        const int code = r["error"].value("code", 0);
        const bool known = code == -32700 || code == -32600 || code == -32601 || code == -32602 || code == -32000;
        if (!known) fuzz::finding("an error answer has a code the protocol does not list (or an internal error)", r.dump());
        if (!r["error"]["message"].is_string()) fuzz::finding("an error answer has no message", r.dump());
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view stream(reinterpret_cast<const char*>(data), size);
    if (stream.find("reload") != std::string_view::npos) return 0;
    std::size_t begin = 0;
    while (begin <= stream.size()) {
        std::size_t end = stream.find('\n', begin);
        if (end == std::string_view::npos) end = stream.size();
        const std::string_view line = stream.substr(begin, end - begin);
        begin = end + 1;
        const std::string answer = session().answer(line);
        if (answer.empty()) continue;
        if (answer.find('\n') != std::string::npos) fuzz::finding("an answer spans several lines", std::string(line));
        const json r = json::parse(answer, nullptr, /*allow_exceptions=*/false);
        if (r.is_discarded()) fuzz::finding("an answer is not JSON", answer);
        if (r.is_array()) {
            for (const json& one : r) check_response(one, line);
        } else {
            check_response(r, line);
        }
    }
    return 0;
}
