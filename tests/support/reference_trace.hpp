// The reference traces' view of a governor call, as a request to policies/reference.policy:
// shared by the trace-replay test and the governor benchmark.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ethos::test {

inline // The reference's view of one decision, as the reference policy's blackboard.
nlohmann::json request_of(const nlohmann::json& trace, const nlohmann::json& decision) {
    static const char* states[] = {"", "issued", "snoozed", "acknowledged", "completed"};
    const nlohmann::json& in = trace["inputs"];
    nlohmann::json bb;
    const nlohmann::json& rem = decision["reminder"];
    if (rem.is_null()) {
        bb["reminder"] = nullptr;
        bb["time_since_reminder"] = nullptr;
        bb["missed"] = in["timer"]["missed_doses"];
    } else {
        bb["reminder"] = {{"state", states[rem["state"].get<int>()]}, {"time", rem["time"]}, {"medicine", rem["med_name"]},
                          {"followups", rem["no_of_followups"]}, {"snoozes", rem["no_of_snoozes"]}};
        bb["time_since_reminder"] = decision["robot_time"].get<int>() - rem["time"].get<int>();
        bb["missed"] = rem["timer_missed_doses"];
    }
    const nlohmann::json& instructions = decision["instructions"];
    if (instructions.empty()) {
        bb["instruction"] = nullptr;
    } else {
        const std::string first = instructions[0].get<std::string>();
        bb["instruction"] = first.substr(0, first.find(':'));
    }
    bb["took_meds"] = decision["took_meds"];
    bb["timer_medicine"] = in["timer"]["med_name"];
    bb["time_of_day"] = in["time_of_day"];
    nlohmann::json candidates = nlohmann::json::array();
    for (const nlohmann::json& c : decision["candidates"]) candidates.push_back(c["action"]);
    return {{"character", in["character"]}, {"candidates", candidates}, {"blackboard", bb}};
}


}  // namespace ethos::test
