// Fuzz target: one governor decision on a fuzzed request, with policies/facility.policy and its
// case base loaded once (ethos::Policy) and one ethos::Decider deciding. Two kinds of input:
//   - text starting with `{` (after blanks) is the JSON `ethos decide --input` reads
//     ({"character": …, "candidates": […], "blackboard": {…}}), for the decoder's sake;
//   - any other bytes are read by a FuzzedDataProvider into a request of the right shape (every
//     input of its type: edge numbers, enum members or labels, records, lists, none), so that
//     nearly every input reaches the governor; it goes through the same decoder (read_request).
// JSON that does not parse, or a request the decoder rejects, is a pass. An accepted request's
// blackboard must hold only values of the inputs' declared types, inside their declared [lo, hi]
// (fuzz/requests.hpp: outside_declared; fuzz/blackboard.cpp does the same on generated ranges at
// the edges of int and double). A decoded request is decided (the decider refusing it is a finding) and the decision rendered as text and JSON. The
// decision must rate every candidate, recommend and execute one of them.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "api/access.hpp"
#include "common.hpp"
#include "requests.hpp"
#include "ethos/json.hpp"

namespace {

using namespace ethos;
using nlohmann::json;

// The facility policy (a case base that does not load is a load problem, so a finding) and the
// one decider of this thread, kept from one input to the next as a robot keeps it.
struct Facility {
    Policy policy;
    Decider decider;

    explicit Facility(Policy p) : policy(std::move(p)), decider(policy) {}
};

Facility& facility() {
    static Facility f(fuzz::load_policy(fuzz::source_dir() / "policies" / "facility.policy"));
    return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Facility& f = facility();
    // The program's types, for building a request of the right shape.
    const governor::Program& program = detail::Access::data(f.policy)->program();
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    json request_json;
    if (first != std::string_view::npos && text[first] == '{') {
        request_json = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
        if (request_json.is_discarded()) return 0;
    } else {
        FuzzedDataProvider in(data, size);
        request_json = fuzz::structured_request(in, program);
    }
    auto request = read_request(f.policy, request_json);
    if (!request) return 0;
    if (std::string why = fuzz::outside_declared(request->blackboard, program); !why.empty())
        fuzz::finding("read_request accepted a value outside its input's declared type or range", why + "\n" + request_json.dump());
    if (Status done = f.decider.decide(request->blackboard, request->candidates, request->character); !done)
        fuzz::finding("the decider refused a request the decoder accepted", done.error().message);
    const Decision& d = f.decider.decision();
    if (d.size() != request->candidates.size()) fuzz::finding("the decision rated a different number of candidates");
    if (d.executed() >= d.size()) fuzz::finding("the executed candidate is not one of the candidates");
    if (d.recommended().empty()) fuzz::finding("the decision recommends nothing");
    for (std::uint32_t r : d.recommended())
        if (r >= d.size()) fuzz::finding("a recommended candidate is not one of the candidates");
    (void)d.text();
    (void)to_json(d).dump();
    return 0;
}
