#include "render/run_json.hpp"

#include "engine/scenario/timeline.hpp"
#include "render/decision.hpp"

namespace ethos::render {

using nlohmann::ordered_json;

ordered_json run_json(const scenario::Trace& t, const governor::Program& p, const SourceSet* sources) {
    ordered_json out;
    out["schema"] = "ethos-trace/1";
    out["run"] = {{"scenario", t.scenario}, {"description", t.description}, {"world", t.world}, {"policy", t.policy},
                  {"governor", t.governor}, {"character_label", t.character}, {"steps", t.steps_run},
                  {"step_limit", t.step_limit}};
    ordered_json character = ordered_json::object();
    for (std::size_t i = 0; i < t.traits.size(); ++i) {
        const auto& [name, v] = t.traits[i];
        if (i < t.levels.size() && !t.levels[i].empty()) character[name] = t.levels[i];   // an enum trait: its level
        else character[name] = v;
    }
    ordered_json params = ordered_json::object();
    for (const auto& [name, v] : t.params) params[name] = value_json(v, p);
    out["inputs"] = {{"character", character}, {"params", params}};
    out["timeline"] = scenario::timeline_text(t, p);
    ordered_json decisions = ordered_json::array();
    for (const scenario::DecisionRecord& d : t.decisions) {
        ordered_json j;
        j["step"] = d.step;
        j["agent"] = t.agents[d.agent].id;
        ordered_json bb = ordered_json::object();
        for (std::size_t i = 0; i < p.inputs.size() && i < d.blackboard.size(); ++i) bb[p.inputs[i].name] = value_json(d.blackboard[i], p);
        j["blackboard"] = bb;
        const ordered_json decision = decision_json(d.decision, p);
        for (auto it = decision.begin(); it != decision.end(); ++it) j[it.key()] = it.value();
        decisions.push_back(std::move(j));
    }
    out["decisions"] = decisions;
    ordered_json messages = ordered_json::array();
    for (const scenario::Message& m : t.messages)
        messages.push_back({{"step", m.step}, {"from", t.agents[m.from].id}, {"to", t.agents[m.to].id}, {"text", m.text}});
    out["messages"] = messages;
    ordered_json records = ordered_json::array();
    for (const scenario::Note& n : t.notes) records.push_back(n.text);
    out["records"] = records;
    ordered_json final_state = ordered_json::object();
    for (std::size_t a = 0; a < t.final_state.size(); ++a) {
        ordered_json vars = ordered_json::object();
        for (const scenario::VarState& v : t.final_state[a]) vars[v.name] = value_json(v.value, p);
        final_state[t.agents[a].name] = vars;
    }
    out["final_state"] = final_state;
    if (t.ended) {
        ordered_json e = {{"step", t.ended->step}, {"agent", t.agents[t.ended->agent].id}, {"reason", t.ended->reason}};
        if (sources) e["at"] = sources->position(t.ended->where);
        out["ended"] = e;
    }
    if (t.fault) {
        ordered_json f = {{"step", t.fault->step}, {"message", t.fault->message}};
        if (t.fault->located && sources) f["at"] = sources->position(t.fault->where);
        out["fault"] = f;
    }
    return out;
}

}  // namespace ethos::render
