// ethos::Scenarios and ethos::Runner: a scenario file through the pipeline, and its runs.
#include <fmt/format.h>

#include <algorithm>
#include <fmt/ranges.h>
#include <set>
#include <system_error>

#include "api/access.hpp"
#include "api/pipeline.hpp"
#include "engine/compiler/compiler.hpp"
#include "ethos/project.hpp"
#include "grammar/parser.hpp"
#include "grammar/read_file.hpp"
#include "grammar/suggest.hpp"
#include "render/run_text.hpp"

namespace ethos {

namespace fs = std::filesystem;
using detail::ScenariosData;

namespace {

fs::path real(const fs::path& p) {
    std::error_code ec;
    fs::path abs = fs::absolute(p, ec);
    if (ec) return p.lexically_normal();
    fs::path c = fs::weakly_canonical(abs, ec);
    return ec ? abs.lexically_normal() : c;
}

// A policy file as outputs name it: its path from the root of the project that holds it (the
// nearest folder above it with an ethos.toml; the shipped share/ethos is one), or, in none, from
// the folder of the file that was run. Never absolute, so that it reads the same wherever the
// project or the installed tree lies.
std::string shown_policy(const std::string& loaded, const fs::path& root_file) {
    const fs::path file = real(loaded);
    fs::path base;
    if (auto manifest = Project::locate(file.parent_path())) base = real(manifest->parent_path());
    else base = real(root_file).parent_path();
    const fs::path rel = file.lexically_relative(base);
    return rel.empty() ? file.filename().generic_string() : rel.generic_string();
}

// Each scenario's policy, the file that was loaded for it (its `policy "…"` as found, or the
// table's `policy:`, or --policy), replacing the text the scenario wrote; a scenario that names
// none runs with the governor's own file.
void name_policies(scenario::RunProgram& run, const check::CheckedProgram& program, const SourceSet& sources, const fs::path& root_file) {
    const std::vector<check::Module>& modules = program.program.modules;
    std::string governor_file;
    for (const check::Symbol& s : program.symbols)
        if (s.kind == check::SymbolKind::governor && s.name == run.governor.name) governor_file = sources.file(s.range.file).path();
    for (scenario::ScenarioDesc& sc : run.scenarios) {
        std::string loaded = governor_file;
        for (const check::Module& m : modules)
            for (const ast::Decl& d : m.ast.decls) {
                if (d.kind != ast::DeclKind::scenario || !(d.range == sc.range)) continue;
                for (const ast::ScenarioItem& item : d.items)
                    if (auto it = m.policies.find(&item); item.kind == ast::ScenarioItemKind::policy && it != m.policies.end())
                        loaded = sources.file(modules[it->second].file).path();
            }
        if (!loaded.empty()) sc.policy = shown_policy(loaded, root_file);
    }
}

}  // namespace

Scenarios::Scenarios(std::shared_ptr<const ScenariosData> data) : data_(std::move(data)) {}

Loaded<Scenarios> Scenarios::load(const std::filesystem::path& file, const ScenarioOptions& options) {
    Loaded<Scenarios> out;
    pipeline::Files files;
    files.roots = {file.string()};
    files.stdlib = options.stdlib;
    files.import_path = options.import_path;
    files.policy_override = options.policy;
    files.warn_unused = false;
    pipeline::Checked checked = pipeline::check(files);
    out.problems = pipeline::problems(checked.diags, *checked.sources, &out.unlisted);
    if (!checked.ok()) return out;
    const check::CheckedProgram& program = checked.programs.front();
    auto data = std::make_shared<ScenariosData>();
    const bool idle = std::none_of(program.symbols.begin(), program.symbols.end(), [](const check::Symbol& x) {
        return x.module == 0 && (x.kind == check::SymbolKind::scenario || x.kind == check::SymbolKind::table);
    });
    if (idle && options.allow_idle) {
        data->sources = std::move(checked.sources);
        out.value = Scenarios(std::move(data));
        return out;
    }
    auto compiled = compiler::compile_run(program, *checked.sources);
    if (!compiled) {
        out.problems.push_back(pipeline::compile_problem(file.string(), compiled.error().message));
        return out;
    }
    data->run = std::move(compiled).value();
    name_policies(data->run, program, *checked.sources, file);
    auto policy = std::make_shared<detail::PolicyData>();
    policy->sources = std::move(checked.sources);
    pipeline::GovernorOptions g;
    if (options.case_base) g.case_base = options.case_base->string();
    policy->governor = pipeline::build_governor(std::move(data->run.governor), *policy->sources, g);
    data->run.governor = {};
    if (policy->governor->knowledge_error()) {
        out.problems.push_back(pipeline::knowledge_problem(*policy->governor, *policy->sources));
        return out;
    }
    detail::finish_policy(*policy);
    data->policy_data = policy;
    data->policy = detail::Access::make_policy(std::move(policy));
    out.value = Scenarios(std::move(data));
    return out;
}

bool Scenarios::has_governor() const { return data_->policy.has_value(); }
const Policy& Scenarios::policy() const { return *data_->policy; }

std::vector<std::string> Scenarios::scenarios() const {
    std::vector<std::string> out;
    for (const scenario::ScenarioDesc& s : data_->run.scenarios)
        if (s.range.file == 0) out.push_back(s.name);
    return out;
}

std::vector<std::string> Scenarios::tables() const {
    std::vector<std::string> out;
    for (const scenario::TableDesc& t : data_->run.tables)
        if (t.range.file == 0) out.push_back(t.name);
    return out;
}

namespace {

// A place searched for a scenario: a project's files (its `table` first), or a folder's.
struct SearchPlace {
    std::string label;                      // "the project `st-anne` in the current folder"
    fs::path root;                          // what a path is taken from
    std::vector<fs::path> files;            // the scenario files whose own declarations count
    std::optional<fs::path> table;          // whose imported scenarios count after them
    std::vector<fs::path> import_path;      // for the table's imports
};

bool regular(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

// Files and folders (each folder's *.scenario files at any depth, sorted), each file once.
std::vector<fs::path> scenario_files_of(const std::vector<fs::path>& entries) {
    std::vector<fs::path> out;
    auto add = [&](const fs::path& p) {
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    };
    for (const fs::path& e : entries) {
        std::error_code ec;
        if (fs::is_directory(e, ec)) {
            std::vector<fs::path> found;
            for (auto it = fs::recursive_directory_iterator(e, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
                if (it->path().extension() == ".scenario" && regular(it->path())) found.push_back(it->path());
            std::sort(found.begin(), found.end());
            for (const fs::path& f : found) add(f);
        } else if (regular(e)) {
            add(e);
        }
    }
    return out;
}

// The scenarios a file declares itself (not its imports); none when it cannot be read or parsed.
std::vector<std::string> declared_scenarios(const fs::path& file) {
    auto text = read_file(file, 4u << 20);
    if (!text) return {};
    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t id = sources.add(file.string(), std::move(text).value());
    std::vector<std::string> out;
    if (auto m = parse_module(sources, id, diags))
        for (const ast::Decl& d : m->decls)
            if (d.kind == ast::DeclKind::scenario) out.push_back(d.name.text);
    return out;
}

// The scenarios of a table file's program: its own and its imports'.
std::vector<std::string> program_scenarios(const fs::path& file, const std::vector<fs::path>& import_path) {
    pipeline::Files files = pipeline::root(file.string(), true);
    files.import_path = import_path;
    const pipeline::Checked parsed = pipeline::check(files);
    std::vector<std::string> out;
    for (const check::Program& p : parsed.parsed)
        for (const check::Module& m : p.modules)
            for (const ast::Decl& d : m.ast.decls)
                if (d.kind == ast::DeclKind::scenario) out.push_back(d.name.text);
    return out;
}

SearchPlace project_place(const Project& p, std::string label, std::vector<fs::path> import_path) {
    SearchPlace out;
    out.label = std::move(label);
    out.root = p.root;
    std::vector<fs::path> entries;
    if (p.table) entries.push_back(*p.table);
    entries.insert(entries.end(), p.scenarios.begin(), p.scenarios.end());
    out.files = scenario_files_of(entries);
    out.table = p.table;
    out.import_path = std::move(import_path);
    return out;
}

// A folder or file as a message names it: from the current folder (`.`, `../..`, `scenarios/x.scenario`),
// so that what is said holds no path of the machine but the shipped data's.
std::string near(const fs::path& p, const fs::path& current) {
    const fs::path rel = p.lexically_normal().lexically_relative(current.lexically_normal());
    return rel.empty() ? p.string() : rel.generic_string();
}

std::string in(const fs::path& dir, const fs::path& current) {
    const std::string shown = near(dir, current);
    return shown == "." ? std::string("the current folder") : shown;
}

std::vector<SearchPlace> places_of(const ScenarioSearch& s) {
    std::vector<SearchPlace> out;
    std::vector<fs::path> import_path;
    if (s.project) import_path = s.project->import_path;
    if (s.shipped) import_path.push_back(*s.shipped);
    if (s.project)
        out.push_back(project_place(*s.project,
                                     s.project->name.empty() ? fmt::format("the project in {}", in(s.project->root, s.current))
                                                             : fmt::format("the project `{}` in {}", s.project->name, in(s.project->root, s.current)),
                                     import_path));
    if (s.project)
        for (const fs::path& dir : s.project->import_path) {
            SearchPlace p;
            p.label = fmt::format("the import path's {}", near(dir, s.current));
            p.root = dir;
            p.files = scenario_files_of({dir});
            out.push_back(std::move(p));
        }
    if (s.shipped) {
        const fs::path manifest = *s.shipped / Project::file_name;
        Loaded<Project> shipped = regular(manifest) ? Project::load(manifest) : Loaded<Project>{};
        SearchPlace p;
        if (shipped) p = project_place(*shipped.value, "", {*s.shipped});
        p.label = fmt::format("the shipped data in {}", s.shipped->string());
        p.root = *s.shipped;
        out.push_back(std::move(p));
    }
    return out;
}

Problem search_problem(const char* code, const std::string& what, const std::string& message, const std::string& help) {
    return Problem{Severity::error, code, Place{what}, message, help, {},
                   fmt::format("{}: error[{}]: {}\n{}", what, code, message, help.empty() ? "" : "  help: " + help + "\n")};
}

std::string searched(const std::vector<std::string>& labels) {
    return labels.empty() ? std::string("nowhere (no project here and no shipped data)") : fmt::format("{}", fmt::join(labels, "; "));
}

Loaded<FoundScenario> find_path(const std::string& what, const ScenarioSearch& s, const std::vector<SearchPlace>& places) {
    Loaded<FoundScenario> out;
    const fs::path given(what);
    // Anything there is the file meant (a pipe too, `ethos run /dev/stdin`): the loader says what is wrong with it.
    std::error_code ec;
    if (fs::exists(given.is_absolute() ? given : s.current / given, ec)) {
        out.value = FoundScenario{given, {}};
        return out;
    }
    std::vector<std::string> labels{given.is_absolute() ? std::string("the path itself") : std::string("the current folder")};
    if (!given.is_absolute()) {
        std::vector<std::pair<fs::path, std::string>> dirs;
        if (s.project && near(s.project->root, s.current) != ".")
            dirs.emplace_back(s.project->root, fmt::format("the project's root {}", near(s.project->root, s.current)));
        if (s.project)
            for (const fs::path& dir : s.project->import_path) dirs.emplace_back(dir, fmt::format("the import path's {}", near(dir, s.current)));
        if (s.shipped) dirs.emplace_back(*s.shipped, fmt::format("the shipped data in {}", s.shipped->string()));
        for (const auto& [dir, label] : dirs) {
            if (regular(dir / given)) {
                out.value = FoundScenario{(dir / given).lexically_normal(), {}};
                return out;
            }
            labels.push_back(label);
        }
    }
    std::vector<std::string> known;
    for (const SearchPlace& p : places)
        for (const fs::path& f : p.files) known.push_back(f.lexically_relative(p.root).generic_string());
    std::string help = did_you_mean(given.lexically_normal().generic_string(), known);
    help += fmt::format("{}earched {}", help.empty() ? "s" : " S", searched(labels));
    out.problems.push_back(search_problem("E0916", what, "no such scenario file", help));
    return out;
}

}  // namespace

Loaded<FoundScenario> find_scenario(const std::string& what, const ScenarioSearch& s) {
    const std::vector<SearchPlace> places = places_of(s);
    std::error_code ec;
    const bool path = what.find('/') != std::string::npos || what.ends_with(".scenario") || fs::exists(s.current / what, ec);
    if (path) return find_path(what, s, places);
    Loaded<FoundScenario> out;
    std::vector<std::string> names, labels;
    for (const SearchPlace& p : places) {
        labels.push_back(p.label);
        std::vector<fs::path> own;
        for (const fs::path& f : p.files) {
            const std::vector<std::string> declared = declared_scenarios(f);
            names.insert(names.end(), declared.begin(), declared.end());
            if (std::find(declared.begin(), declared.end(), what) != declared.end()) own.push_back(f);
        }
        if (own.size() == 1) {
            out.value = FoundScenario{own.front(), what};
            return out;
        }
        if (own.size() > 1) {
            std::vector<std::string> files;
            for (const fs::path& f : own) files.push_back(near(f, s.current));
            out.problems.push_back(search_problem("E0915", what,
                                                  fmt::format("{} files of {} declare a scenario `{}`: {}", own.size(), p.label, what, fmt::join(files, ", ")),
                                                  fmt::format("name the file: ethos run {} --scenario {}", files.front(), what)));
            return out;
        }
        if (p.table) {
            const std::vector<std::string> imported = program_scenarios(*p.table, p.import_path);
            names.insert(names.end(), imported.begin(), imported.end());
            if (std::find(imported.begin(), imported.end(), what) != imported.end()) {
                out.value = FoundScenario{*p.table, what};
                return out;
            }
        }
    }
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    std::string help = did_you_mean(what, names);
    help += fmt::format("{}earched {}", help.empty() ? "s" : " S", searched(labels));
    out.problems.push_back(search_problem("E0914", what, fmt::format("no scenario is named `{}`", what), help));
    return out;
}

Runner::Runner(const Scenarios& scenarios) : data_(std::make_unique<detail::RunnerData>(detail::Access::data(scenarios))) {}
Runner::~Runner() = default;
Runner::Runner(Runner&&) noexcept = default;
Runner& Runner::operator=(Runner&&) noexcept = default;

Result<std::string> Runner::timeline(std::string_view name, std::optional<std::string_view> character) {
    const scenario::RunProgram& run = data_->scenarios->run;
    const auto it = std::find_if(run.scenarios.begin(), run.scenarios.end(), [&](const scenario::ScenarioDesc& s) { return s.name == name; });
    if (it == run.scenarios.end()) return Error{fmt::format("there is no {}", named("scenario", name))};
    auto setup = data_->interpreter.setup(static_cast<std::uint32_t>(it - run.scenarios.begin()),
                                          character ? std::optional<std::string>(std::string(*character)) : std::nullopt);
    if (!setup) return setup.error();
    const scenario::Trace trace = data_->interpreter.run(setup.value());
    return render::run_text(trace, data_->workspace.program());
}

}  // namespace ethos
