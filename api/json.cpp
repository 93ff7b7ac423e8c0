// ethos/json.hpp: requests decoded by the governor's decoder onto a Blackboard, decisions rendered.
#include "ethos/json.hpp"

#include <fmt/format.h>

#include "api/access.hpp"
#include "api/strict_json.hpp"
#include "engine/governor/request.hpp"
#include "grammar/diagnostic.hpp"
#include "render/decision.hpp"

namespace ethos {

Result<Request> read_request(const Policy& policy, const nlohmann::json& json, std::string_view character) {
    const auto& data = detail::Access::data(policy);
    auto decoded = governor::decode_request(data->program(), json, std::string(character));
    if (!decoded) return decoded.error();
    Request out{Blackboard(policy), {}, Character{decoded->character, std::move(decoded->traits)}};
    detail::BlackboardData& bb = detail::Access::data(out.blackboard);
    bb.values = std::move(decoded->blackboard);
    std::fill(bb.leaves.begin(), bb.leaves.end(), detail::LeafState::set);   // the decoder demands every input
    for (std::uint32_t b : decoded->candidates) out.candidates.push_back(Behaviour{b});
    return out;
}

Result<Request> parse_request(const Policy& policy, std::string_view text, std::string_view character) {
    auto parsed = detail::parse_strict<nlohmann::json>(text, detail::max_request_nesting);
    if (auto* why = std::get_if<detail::StrictJsonError>(&parsed)) return Error{why->message};
    return read_request(policy, std::get<nlohmann::json>(parsed), character);
}

nlohmann::ordered_json request_schema(const Policy& policy) {
    return governor::request_schema(detail::Access::data(policy)->program());
}

nlohmann::ordered_json to_json(const Decision& decision) {
    const governor::Decision& d = detail::Access::decision(decision);
    if (decision.empty()) return nullptr;
    for (std::size_t i = 0; i < decision.size(); ++i) (void)decision.candidate(i).explanation();
    return render::decision_json(d, detail::Access::program(decision));
}

std::string problems_json(const std::vector<Problem>& problems) { return render_json(problems); }

}  // namespace ethos
