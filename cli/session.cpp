#include "cli/session.hpp"

#include "cli/report.hpp"
#include "grammar/write_file.hpp"

namespace ethos::cli {

Session::Session(Scenarios s) : scenarios(std::move(s)), run(detail::Access::data(scenarios)->run) {
    if (!scenarios.has_governor()) return;
    runner.emplace(scenarios);
    governor = &detail::Access::data(*runner).workspace;
    interpreter = &detail::Access::data(*runner).interpreter;
}

const SourceSet& Session::sources() const {
    const auto& data = detail::Access::data(scenarios);
    return data->policy_data ? *data->policy_data->sources : *data->sources;
}

std::unique_ptr<Session> open_session(const Common& common, const SessionOptions& o, int& exit) {
    exit = bad_input;
    ScenarioOptions options;
    if (!o.policy.empty()) options.policy = o.policy;
    if (!o.kb.empty()) options.case_base = o.kb;
    options.stdlib = common.stdlib_dir;
    options.import_path = common.import_path;
    options.allow_idle = o.skip_if_idle;
    Loaded<Scenarios> loaded = Scenarios::load(o.file, options);
    report(common, loaded);
    if (!loaded) return nullptr;
    exit = ok;
    return std::make_unique<Session>(std::move(*loaded.value));
}

bool write_file(const Common& common, const std::string& path, const std::string& text, const char* flag) {
    if (Status written = ethos::write_file(path, text); !written) {
        report_error(common, code::file, fmt::format("{} {}", flag, path), "cannot write the file: " + written.error().message);
        return false;
    }
    return true;
}

std::vector<std::uint32_t> root_scenarios(const Session& s) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < s.run.scenarios.size(); ++i)
        if (s.run.scenarios[i].range.file == 0) out.push_back(i);
    return out;
}

}  // namespace ethos::cli
