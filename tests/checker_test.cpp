// The checker on whole programs: the shipped files pass, and what it learns is right.
#include <doctest/doctest.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <fstream>

#include "engine/catalogue/catalogue.hpp"
#include "api/pipeline.hpp"
#include "engine/checker/program.hpp"
#include "golden.hpp"

namespace ethos::test {
namespace {

struct Checked {
    std::string diagnostics;
    std::size_t errors = 0;
    std::string dump;
};

Checked check_file(const std::filesystem::path& path) {
    const pipeline::Checked checked = pipeline::check(pipeline::root(path.string()));
    Checked out;
    if (!checked.programs.empty()) out.dump = check::dump_checked(checked.programs.front(), *checked.sources);
    for (const auto& d : checked.diags.sorted(*checked.sources)) out.diagnostics += render_text(d, *checked.sources);
    out.errors = checked.diags.error_count();
    return out;
}

}  // namespace

TEST_CASE("checker: every shipped policy and scenario passes `ethos check` without a warning") {
    std::size_t seen = 0;
    for (const char* dir : {"stdlib", "policies", "scenarios"})
        for (const auto& f : files_with(source_dir() / dir, {".policy", ".scenario"})) {
            INFO("file: ", f.string());
            const Checked c = check_file(f);
            CHECK_MESSAGE(c.diagnostics.empty(), c.diagnostics);
            ++seen;
        }
    CHECK(seen >= 14);
}

TEST_CASE("checker: the CLI's `check` passes on every shipped file at once") {
    const std::string files = "stdlib/psrb.policy policies/*.policy policies/medication/*.policy scenarios/*.scenario";
    const Run run = run_ethos(source_dir(), "check " + files);
    CHECK_MESSAGE(run.exit_code == 0, run.output);
    // A clean check says what it covered (its exact text: tests/cli/check_the_project.args.golden):
    // the facility's 63 cases.
    CHECK(run.output.rfind("ethos: checked 15 files: ", 0) == 0);
    CHECK(run.output.find(", 1 case base of 63 cases; no problems\n") != std::string::npos);
    const Run quiet = run_ethos(source_dir(), "check --quiet " + files);
    CHECK(quiet.exit_code == 0);
    CHECK(quiet.output.empty());
}

TEST_CASE("checker: definitions are known to depend on the candidate, the blackboard or the character") {
    const Checked c = check_file(source_dir() / "tests" / "checker" / "dependencies.policy");
    CHECK_MESSAGE(c.errors == 0, c.diagnostics);
    CHECK(c.dump.find("def per_decision: number [depends on blackboard]") != std::string::npos);
    CHECK(c.dump.find("def per_candidate: number [depends on candidate, blackboard]") != std::string::npos);
    CHECK(c.dump.find("def threshold: number [depends on character]") != std::string::npos);
    CHECK(c.dump.find("const limit: int  @") != std::string::npos);
}

TEST_CASE("checker: a none test narrows its path where it holds: `and`, `or`, `if`, `not`, fields, a reduction's `where`") {
    // Each definition would be E0371 without narrowing; where it must not narrow, tests/diagnostics/narrowing_*.
    const Checked c = check_file(source_dir() / "tests" / "checker" / "narrowing.policy");
    CHECK_MESSAGE(c.diagnostics.empty(), c.diagnostics);
    CHECK(c.errors == 0);
    // The narrowed paths are recorded with their plain types, which the compiler then compiles.
    CHECK(c.dump.find("in_where") != std::string::npos);
}

TEST_CASE("checker: `import std.compat.python` makes `pylist` and `pandas_floats` legal") {
    const Checked c = check_file(source_dir() / "tests" / "checker" / "python_compat.policy");
    CHECK_MESSAGE(c.errors == 0, c.diagnostics);
    CHECK(c.diagnostics.find("E0470") == std::string::npos);
    CHECK(c.diagnostics.find("E0471") == std::string::npos);
}

TEST_CASE("checker: `dump --stage checked` and `dump --stage ast` print the stages") {
    const auto dir = source_dir() / "tests" / "checker";
    const Run checked = run_ethos(dir, "dump --stage checked dependencies.policy");
    CHECK(checked.exit_code == 0);
    CHECK(checked.output.find("input missed: int [depends on blackboard]  @dependencies.policy:") != std::string::npos);
    const Run ast = run_ethos(dir, "dump --stage ast dependencies.policy");
    CHECK(ast.exit_code == 0);
    CHECK(ast.output.find("(input@") != std::string::npos);
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("checker: every diagnostic code in the sources is documented in docs/diagnostics.md") {
    const std::string doc = read_file(source_dir() / "docs" / "diagnostics.md");
    std::size_t codes = 0;
    for (const char* dir : {"grammar", "engine"})
        for (const auto& f : files_with(source_dir() / dir, {".cpp"})) {
            const std::string text = read_file(f);
            for (std::size_t i = text.find("\"E0"); i != std::string::npos; i = text.find("\"E0", i + 1)) {
                const std::string code = text.substr(i + 1, 5);
                INFO("code ", code, " in ", f.string());
                CHECK(doc.find("| " + code + " |") != std::string::npos);
                ++codes;
            }
        }
    CHECK(codes > 100);
}

// The converse, that every documented code is emitted by some test, is checked on the codes the
// suite makes ethos emit as it runs (tests/codes/check_codes.py).

TEST_CASE("checker: constants fold +, -, *, / and Python's % (a character's trait may be `9 % 4`)") {
    SourceSet sources;
    Diagnostics diags;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ethos_checker_fold";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "fold.policy") << "traits { care: number in [0, 10]; }\n"
                                          "const k: int = -7 % 3;\n"
                                          "character c \"folded\" { care: 9 % 4 + k; }\n";
    const Checked c = check_file(dir / "fold.policy");
    CHECK(c.diagnostics == "");
    CHECK(c.errors == 0);
}

}  // namespace ethos::test

// ---------------------------------------------------------------- catalogues and tables

namespace ethos::test {
namespace {

using catalogue::TimelineEntry;
using catalogue::TimelinePattern;

TimelinePattern pattern(std::string_view text) {
    auto parsed = catalogue::parse_pattern(text);
    REQUIRE_MESSAGE(std::holds_alternative<catalogue::ParsedPattern>(parsed), text);
    return std::get<catalogue::ParsedPattern>(parsed).pattern;
}

std::vector<TimelineEntry> timeline(std::string_view text) {
    auto t = catalogue::parse_timeline(text);
    REQUIRE_MESSAGE(t.has_value(), text);
    return *t;
}

catalogue::PatternError pattern_error(std::string_view text) {
    auto parsed = catalogue::parse_pattern(text);
    REQUIRE_MESSAGE(std::holds_alternative<catalogue::PatternError>(parsed), text);
    return std::get<catalogue::PatternError>(parsed);
}

// A checked program with the sources it points into.
struct Program {
    pipeline::Checked result;
    const SourceSet& sources;
    const Diagnostics& diags;
    const check::CheckedProgram& checked;
    std::string diagnostics;

    explicit Program(pipeline::Checked r)
        : result(std::move(r)), sources(*result.sources), diags(result.diags), checked(result.programs.at(0)) {
        for (const auto& d : diags.sorted(sources)) diagnostics += render_text(d, sources);
    }
};

std::unique_ptr<Program> check_whole(const std::filesystem::path& path) {
    return std::make_unique<Program>(pipeline::check(pipeline::root(path.string())));
}

std::unique_ptr<Program> check_text(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "ethos_checker_test";
    std::filesystem::create_directories(dir);
    const auto path = dir / name;
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
    }
    return check_whole(path);
}

const std::string tiny_domain = "behaviour wait \"W\";\nbehaviour act \"A\";\nbehaviour call \"CALL\";\n";

}  // namespace

TEST_CASE("catalogue: a pattern is parsed into decisions, candidates and `...`") {
    const TimelinePattern p = pattern("2 REM; 3 SNZ;  10 FUP {FUP:0, REC:0 ,CALL:1}\t...");
    REQUIRE(p.entries.size() == 3);
    CHECK(p.open_ended);
    CHECK(p.entries[0].step == 2);
    CHECK(p.entries[0].code == "REM");
    CHECK_FALSE(p.entries[0].candidates.has_value());
    CHECK(p.entries[2].step == 10);
    REQUIRE(p.entries[2].candidates.has_value());
    CHECK(*p.entries[2].candidates == std::vector<std::pair<std::string, int>>{{"FUP", 0}, {"REC", 0}, {"CALL", 1}});
    // The canonical text, shared with timelines.
    CHECK(catalogue::pattern_text(p) == "2 REM; 3 SNZ; 10 FUP {FUP:0,REC:0,CALL:1} ...");
    CHECK(pattern("2 W; ...") == pattern("2 W ..."));
    CHECK(pattern("2 W...") == pattern("2 W ..."));
    CHECK(pattern("").entries.empty());
    CHECK(pattern("...").open_ended);
    CHECK(catalogue::pattern_text(pattern("...")) == "...");
    CHECK(catalogue::pattern_text(pattern("")) == "");
}

TEST_CASE("catalogue: a timeline's text round-trips") {
    const std::string text = "2 REM; 3 SNZ; 6 REM; 7 ACK; 10 FUP {FUP:0,REC:0,CALL:0}; 11 SNZ";
    const auto t = timeline(text);
    REQUIRE(t.size() == 6);
    CHECK(t[4].candidates.size() == 3);
    CHECK(t[5].candidates.empty());
    CHECK(catalogue::timeline_text(t) == text);
    CHECK(catalogue::timeline_text({}) == "");
    CHECK_FALSE(catalogue::parse_timeline("2 REM ...").has_value());       // a run has no `...`
    CHECK_FALSE(catalogue::parse_timeline("2 REM {REM:1}").has_value());   // nor braces around one candidate
    CHECK_FALSE(catalogue::parse_timeline("2 REM;").has_value());
}

TEST_CASE("catalogue: pattern syntax errors say where, as offsets into the text") {
    auto e = pattern_error("2 W; 3 A {A:1 W:0}");
    CHECK(e.at.begin == 14);
    CHECK(e.message == "expected `,` or `}` in the list of candidates");
    e = pattern_error("2 W; ...; 5 A");
    CHECK(e.at.begin == 5);
    CHECK(e.at.end == 8);
    CHECK(e.message == "`...` may only end a pattern");
    e = pattern_error("2W");
    CHECK(e.at.begin == 1);
    CHECK(e.message == "expected a space between the step and the short code");
    e = pattern_error("2 W;");
    CHECK(e.at.begin == 4);
    CHECK(e.message == "expected a decision after `;`");
    e = pattern_error("2 W 3 A");
    CHECK(e.at.begin == 4);
    e = pattern_error("REM");
    CHECK(e.at.begin == 0);
    e = pattern_error("2 A {A:}");
    CHECK(e.message == "expected the desirability of `A`, 0 or 1");
    e = pattern_error("2 A {}");
    CHECK(e.message == "expected a candidate's short code");
    e = pattern_error("99999999999999999999 A");
    CHECK(e.message == "the step `99999999999999999999` does not fit in 64 bits");
    // Desirabilities other than 0 and 1 are the checker's business, so they parse.
    CHECK((*pattern("2 A {A:7,W:99999999999}").entries[0].candidates)[1].second == INT_MAX);
}

TEST_CASE("catalogue: matching is one decision to one entry, braces for several candidates") {
    const TimelinePattern closed = pattern("2 W; 5 A {A:1,W:0}");
    CHECK(catalogue::matches(closed, timeline("2 W; 5 A {A:1,W:0}")));
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W; 5 A {A:1,W:0}; 8 W")));  // the run went on
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W")));                      // it stopped early
    CHECK_FALSE(catalogue::matches(closed, timeline("3 W; 5 A {A:1,W:0}")));       // another step
    CHECK_FALSE(catalogue::matches(closed, timeline("2 A; 5 A {A:1,W:0}")));       // another behaviour
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W; 5 A {A:1,W:1}")));       // another desirability
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W; 5 A {W:0,A:1}")));       // another order
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W; 5 A {A:1,W:0,CALL:0}"))); // another candidate
    // Without braces, the decision had a single candidate.
    CHECK_FALSE(catalogue::matches(pattern("2 W; 5 A"), timeline("2 W; 5 A {A:1,W:0}")));
    CHECK_FALSE(catalogue::matches(closed, timeline("2 W; 5 A")));
    // `...`: the run may go on, but not stop early.
    const TimelinePattern open = pattern("2 W; 5 A {A:1,W:0} ...");
    CHECK(catalogue::matches(open, timeline("2 W; 5 A {A:1,W:0}")));
    CHECK(catalogue::matches(open, timeline("2 W; 5 A {A:1,W:0}; 8 W; 9 CALL {CALL:1,W:1}")));
    CHECK_FALSE(catalogue::matches(open, timeline("2 W")));
    CHECK_FALSE(catalogue::matches(open, timeline("2 W; 6 A {A:1,W:0}; 8 W")));
    // The empty pattern is the run without decisions; `...` alone is any run.
    CHECK(catalogue::matches(pattern(""), {}));
    CHECK_FALSE(catalogue::matches(pattern(""), timeline("2 W")));
    CHECK(catalogue::matches(pattern("..."), {}));
    CHECK(catalogue::matches(pattern("..."), timeline("2 W; 3 A")));
}

TEST_CASE("catalogue: the first matching entry gives the id") {
    catalogue::CatalogueInfo c;
    c.entries.push_back({7, "waits for good", pattern("2 W; 3 W ..."), {}});
    c.entries.push_back({3, "waits twice", pattern("2 W; 3 W"), {}});
    c.entries.push_back({9, "anything else", pattern("..."), {}});
    CHECK(catalogue::match_catalogue(c, timeline("2 W; 3 W")) == 7);  // both 7 and 3 match: 7 comes first
    CHECK(catalogue::match_catalogue(c, timeline("2 W; 3 W; 4 A")) == 7);
    CHECK(catalogue::match_catalogue(c, timeline("2 A")) == 9);
    c.entries.pop_back();
    CHECK_FALSE(catalogue::match_catalogue(c, timeline("2 A")).has_value());
    CHECK_FALSE(catalogue::match_catalogue(catalogue::CatalogueInfo{}, timeline("2 A")).has_value());
}

TEST_CASE("catalogue: the paper's behaviours are checked into the program, and each names its own timeline") {
    const auto p = check_whole(source_dir() / "scenarios" / "behaviours.scenario");
    CHECK_MESSAGE(p->diagnostics.empty(), p->diagnostics);
    REQUIRE(p->checked.catalogues.size() == 1);
    const catalogue::CatalogueInfo& c = p->checked.catalogues[0];
    CHECK(p->checked.symbols[c.symbol].name == "paper_behaviours");
    CHECK(p->checked.symbols[c.symbol].kind == check::SymbolKind::catalogue);
    CHECK(p->checked.catalogue(c.symbol) == &c);
    REQUIRE(c.entries.size() == 7);
    for (std::size_t i = 0; i < c.entries.size(); ++i) {
        const catalogue::CatalogueEntry& e = c.entries[i];
        INFO("behaviour ", e.id);
        CHECK(e.id == static_cast<std::int64_t>(i + 1));
        CHECK_FALSE(e.doc.empty());
        CHECK(e.pattern.open_ended == (e.id == 1));
        // The run the pattern describes, without its `...`, is the pattern's own behaviour.
        TimelinePattern closed = e.pattern;
        closed.open_ended = false;
        CHECK(catalogue::match_catalogue(c, timeline(catalogue::pattern_text(closed))) == e.id);
    }
    // Behaviour 1's loop goes on in a longer run; no entry describes a run that stops at step 7.
    const std::string b1 = catalogue::pattern_text(TimelinePattern{c.entries[0].pattern.entries, false});
    CHECK(catalogue::match_catalogue(c, timeline(b1 + "; 30 REM; 31 ACK")) == 1);
    CHECK_FALSE(catalogue::match_catalogue(c, timeline("2 REM; 3 SNZ; 6 REM; 7 ACK")).has_value());
    // Two of the reference's timelines (traces case3.json and case13.json).
    CHECK(catalogue::match_catalogue(c, timeline("2 REM; 3 SNZ; 6 REM; 7 ACK; 10 CALL {FUP:0,REC:0,CALL:1}")) == 6);
    CHECK(catalogue::match_catalogue(c, timeline("2 REM; 3 SNZ; 6 REM; 7 ACK; 10 FUP {FUP:0,REC:0,CALL:0}; 11 SNZ; 14 REM; "
                                             "15 ACK; 18 REC {FUP:0,REC:1,CALL:0}")) == 7);
}

namespace {

// The `behaviour_id(…)` calls on the left of the scenarios' `expect … == …`.
std::vector<const ast::Expr*> behaviour_id_calls(const check::CheckedProgram& checked) {
    std::vector<const ast::Expr*> calls;
    for (const auto& m : checked.program.modules)
        for (const auto& d : m.ast.decls)
            for (const auto& item : d.items) {
                if (item.kind != ast::ScenarioItemKind::expect || item.value->kind != ast::ExprKind::binary) continue;
                const ast::Expr& call = *item.value->operands[0];
                if (call.kind == ast::ExprKind::call && call.operands[0]->name.text == "behaviour_id") calls.push_back(&call);
            }
    return calls;
}

}  // namespace

TEST_CASE("catalogue: `behaviour_id()` is bound to the catalogue the scenario sees") {
    const auto p = check_whole(source_dir() / "scenarios" / "case1.scenario");
    CHECK_MESSAGE(p->diagnostics.empty(), p->diagnostics);
    std::size_t calls = 0;
    for (const ast::Expr* call : behaviour_id_calls(p->checked)) {
        const check::Binding* b = p->checked.binding(*call);
        REQUIRE(b != nullptr);
        CHECK(b->kind == check::Binding::Kind::symbol);
        CHECK(p->checked.symbols[b->a].name == "paper_behaviours");
        CHECK(p->checked.catalogue(b->a) != nullptr);
        CHECK(p->checked.type_name(p->checked.type_of(*call)) == "int?");
        ++calls;
    }
    CHECK(calls == 1);

    // With a name, and through an alias.
    const auto named = check_text("named.scenario", tiny_domain +
                                                        "catalogue first { 1: \"2 W\"; }\n"
                                                        "catalogue second { 1: \"2 A\"; 2: \"...\"; }\n"
                                                        "world w { steps 3; }\n"
                                                        "scenario s { world w; expect behaviour_id(second) == 2; }\n");
    CHECK_MESSAGE(named->diagnostics.empty(), named->diagnostics);
    bool bound = false;
    for (const ast::Expr* call : behaviour_id_calls(named->checked))
        if (const check::Binding* b = named->checked.binding(*call)) bound = named->checked.symbols[b->a].name == "second";
    CHECK(bound);
    check_text("_lib.scenario", tiny_domain + "catalogue runs { 1: \"2 W\"; }\n");
    const auto aliased = check_text("aliased.scenario", "import \"_lib.scenario\" as lib;\n"
                                                        "world w { steps 3; }\n"
                                                        "scenario s { world w; expect behaviour_id(lib.runs) == 1; }\n");
    CHECK_MESSAGE(aliased->diagnostics.empty(), aliased->diagnostics);
    // Unqualified, the aliased catalogue is not visible.
    const auto hidden = check_text("hidden.scenario", "import \"_lib.scenario\" as lib;\n"
                                                      "world w { steps 3; }\n"
                                                      "scenario s { world w; expect behaviour_id() == 1; }\n");
    CHECK(hidden->diagnostics.find("error[E0457]: no catalogue is visible here") != std::string::npos);
}

TEST_CASE("catalogue: a pattern's errors point into the string, through its escapes") {
    const auto p = check_text("escapes.scenario", tiny_domain + "catalogue c {\n  1: \"2 W; 3 A \\{A:1,W:0\\}; 4 X\";\n}\n");
    // Line 5: `  1: "2 W; 3 A \{A:1,W:0\}; 4 X";` — `X` is column 31 (two escapes before it).
    CHECK(p->diagnostics.find("escapes.scenario:5:31: error[E0453]: no behaviour has the short code `X`") != std::string::npos);
    const auto q = check_text("newline.scenario", tiny_domain + "catalogue c { 1: \"2 W;\\n3 A {A:1,W:2}\"; }\n");
    CHECK(q->diagnostics.find("newline.scenario:4:36: error[E0456]: a desirability is 0 or 1, not 2") != std::string::npos);
}

TEST_CASE("table: the paper's Table 1 names the catalogue, six scenarios and four characters") {
    const auto p = check_whole(source_dir() / "scenarios" / "table1.scenario");
    CHECK_MESSAGE(p->diagnostics.empty(), p->diagnostics);
    REQUIRE(p->checked.tables.size() == 1);
    const check::TableInfo& t = p->checked.tables[0];
    CHECK(p->checked.symbols[t.symbol].name == "table1");
    CHECK(p->checked.symbols[t.symbol].kind == check::SymbolKind::table);
    CHECK(p->checked.symbols[t.catalogue].name == "paper_behaviours");
    REQUIRE(t.scenarios.size() == 6);
    for (std::size_t i = 0; i < 6; ++i) {
        CHECK(p->checked.symbols[t.scenarios[i]].kind == check::SymbolKind::scenario);
        CHECK(p->checked.symbols[t.scenarios[i]].name == "case" + std::to_string(i + 1));
    }
    CHECK(t.characters == std::vector<std::string>{"a", "ar", "arw", "wr"});
    const std::string dump = check::dump_checked(p->checked, p->sources);
    CHECK(dump.find("table table1 = catalogue paper_behaviours; scenarios case1, case2, case3, case4, case5, case6; "
                    "characters a, ar, arw, wr\n") != std::string::npos);
    CHECK(dump.find("catalogue paper_behaviours entry 6 = 2 REM; 3 SNZ; 6 REM; 7 ACK; 10 CALL {FUP:0,REC:0,CALL:1}\n") !=
          std::string::npos);
}

TEST_CASE("table: characters are looked up in each scenario's policy, and wrong kinds and empty lists are errors") {
    check_text("_policy.policy", tiny_domain + "traits { care: number in [0, 10]; }\ncharacter kind { care: 9; }\n");
    const std::string head = "catalogue runs { 1: \"2 W\"; }\nworld w { steps 3; }\n"
                             "scenario s { world w; policy \"_policy.policy\"; }\nscenario u { world w; }\n";
    auto p = check_text("ok.scenario", "import \"_policy.policy\";\n" + head +
                                           "table t { catalogue: runs; scenarios: [s]; characters: [kind]; }\n");
    CHECK_MESSAGE(p->diagnostics.empty(), p->diagnostics);
    // `u` has no policy: it looks in its own file, where `kind` is not declared.
    p = check_text("own.scenario", head + "table t { catalogue: runs; scenarios: [s, u]; characters: [kind]; }\n");
    CHECK(p->diagnostics.find("error[E0461]: there is no character `kind` for scenario `u`") != std::string::npos);
    p = check_text("kinds.scenario", head + "table t { catalogue: s; scenarios: [runs]; characters: [\"kind\"]; }\n");
    CHECK(p->diagnostics.find("error[E0363]: `s` is a scenario, not a catalogue") != std::string::npos);
    CHECK(p->diagnostics.find("error[E0363]: `runs` is a catalogue, not a scenario") != std::string::npos);
    CHECK(p->diagnostics.find("error[E0362]: expected the name of a character") != std::string::npos);
    CHECK(p->checked.tables.empty());
    p = check_text("empty.scenario", head + "table t { catalogue: runs; scenarios: [s]; characters: []; }\n");
    CHECK(p->diagnostics.find("error[E0460]: table `t` lists no characters") != std::string::npos);
    p = check_text("twice.scenario", head + "table t { catalogue: runs; catalogue: runs; scenarios: [s, s]; characters: [a]; }\n");
    CHECK(p->diagnostics.find("error[E0321]: property `catalogue` is given twice") != std::string::npos);
    CHECK(p->diagnostics.find("error[E0365]: `s` is listed twice") != std::string::npos);
}

TEST_CASE("catalogue and table: never reported as unused, even in a complete program") {
    const auto p = check_text("complete.scenario", tiny_domain +
                                                       "catalogue runs { 1: \"2 W\"; }\n"
                                                       "world w { steps 3; }\n"
                                                       "scenario s { world w; }\n"
                                                       "table t { catalogue: runs; scenarios: [s]; characters: [x]; }\n");
    CHECK(p->diagnostics.find("W0001") == std::string::npos);
    CHECK(p->diagnostics.find("E0461") != std::string::npos);  // `x` is no character of `s`
}

}  // namespace ethos::test

// ---------------------------------------------------------------- node ids

namespace ethos::test {
namespace {

// Deep copies: the same nodes (ids included) at other addresses.
ast::ExprPtr copy(const ast::Expr& e);

ast::ExprPtr copy(const ast::ExprPtr& e) { return e ? copy(*e) : nullptr; }

ast::Pattern copy(const ast::Pattern& p) {
    ast::Pattern out;
    out.kind = p.kind;
    out.range = p.range;
    out.id = p.id;
    out.literal = copy(p.literal);
    out.path = p.path;
    return out;
}

ast::ExprPtr copy(const ast::Expr& e) {
    auto out = std::make_unique<ast::Expr>();
    out->kind = e.kind;
    out->range = e.range;
    out->id = e.id;
    out->height = e.height;
    out->op = e.op;
    out->int_value = e.int_value;
    out->number_value = e.number_value;
    out->bool_value = e.bool_value;
    out->spelling = e.spelling;
    for (const ast::StringPart& part : e.parts) out->parts.push_back({part.text, copy(part.expr)});
    out->name = e.name;
    for (const ast::ExprPtr& operand : e.operands) out->operands.push_back(copy(operand));
    out->where = copy(e.where);
    for (const ast::Arg& a : e.args) out->args.push_back({a.label, copy(a.value)});
    for (const ast::Arm& arm : e.arms) {
        ast::Arm c;
        for (const ast::Pattern& p : arm.patterns) c.patterns.push_back(copy(p));
        c.value = copy(arm.value);
        c.range = arm.range;
        out->arms.push_back(std::move(c));
    }
    return out;
}

ast::Type copy(const ast::Type& t) {
    ast::Type out;
    out.kind = t.kind;
    out.range = t.range;
    out.id = t.id;
    out.optional = t.optional;
    out.name = t.name;
    if (t.element) out.element = std::make_unique<ast::Type>(copy(*t.element));
    out.lo = copy(t.lo);
    out.hi = copy(t.hi);
    return out;
}

bool same(const check::Binding* a, const check::Binding* b) {
    if (!a || !b) return a == b;
    return a->kind == b->kind && a->a == b->a && a->b == b->b;
}

// Walks an original tree and its copy side by side: every node must read the same from the
// checked program; `ids` collects the expressions' ids; `bound` counts the bound nodes.
void compare(const check::CheckedProgram& cp, const ast::Expr& original, const ast::Expr& copied,
             std::vector<std::uint32_t>& ids, std::size_t& bound) {
    REQUIRE(&original != &copied);
    ids.push_back(original.id);
    CHECK(copied.id == original.id);
    CHECK(cp.type_of(copied) == cp.type_of(original));
    CHECK(same(cp.binding(copied), cp.binding(original)));
    if (cp.binding(original)) ++bound;
    for (std::size_t i = 0; i < original.operands.size(); ++i)
        if (original.operands[i]) compare(cp, *original.operands[i], *copied.operands[i], ids, bound);
    for (std::size_t i = 0; i < original.args.size(); ++i) compare(cp, *original.args[i].value, *copied.args[i].value, ids, bound);
    for (std::size_t i = 0; i < original.arms.size(); ++i) {
        for (std::size_t j = 0; j < original.arms[i].patterns.size(); ++j) {
            const ast::Pattern& p = original.arms[i].patterns[j];
            CHECK(same(cp.binding(copied.arms[i].patterns[j]), cp.binding(p)));
            if (cp.binding(p)) ++bound;
        }
        compare(cp, *original.arms[i].value, *copied.arms[i].value, ids, bound);
    }
}

}  // namespace

TEST_CASE("checked program: what it learnt is found from a copy of the tree, by ids unique across modules") {
    check_text("_ids_lib.policy", "enum Level { low \"low\", high \"high\" }\n"
                                  "fn doubled(x: number) -> number = x * 2.0;\n");
    const auto p = check_text("ids.policy", "import \"_ids_lib.policy\";\n" + tiny_domain +
                                                "input dose: number in [0, 9];\n"
                                                "input count: int in [1, 5];\n"
                                                "input level: Level;\n"
                                                "def score: number = doubled(dose) + match level { Level.low => 1.0, Level.high => 2.0 };\n"
                                                "rule 1 \"act only when it scores\" { when score > 3.0 and count > 1; forbid act; }\n");
    CHECK_MESSAGE(p->diags.error_count() == 0, p->diagnostics);
    const check::CheckedProgram& cp = p->checked;
    REQUIRE(cp.program.modules.size() >= 2);

    std::vector<std::uint32_t> ids;
    std::size_t values = 0, bound = 0, ranged = 0;
    for (const check::Module& m : cp.program.modules)
        for (const ast::Decl& d : m.ast.decls) {
            if (d.value) {
                const ast::ExprPtr copied = copy(*d.value);
                compare(cp, *d.value, *copied, ids, bound);
                CHECK(cp.type_of(*copied) != cp.types.error());
                ++values;
            }
            if (d.type && cp.bounds(*d.type)) {
                const ast::Type copied = copy(*d.type);
                REQUIRE(cp.bounds(copied) != nullptr);
                CHECK(*cp.bounds(copied) == *cp.bounds(*d.type));
                CHECK((cp.int_bounds(copied) == nullptr) == (cp.int_bounds(*d.type) == nullptr));
                if (const auto* exact = cp.int_bounds(copied)) CHECK(*exact == std::pair<std::int64_t, std::int64_t>{1, 5});
                ++ranged;
            }
        }
    CHECK(values >= 3);   // the fn in the imported module, the def and the rule's `when`
    CHECK(ranged == 2);
    CHECK(bound >= 5);    // dose, doubled, level, the two enum members, score, count…
    // One numbering for the whole program: no expression of either module shares an id.
    std::sort(ids.begin(), ids.end());
    CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
    CHECK(ids.back() < cp.program.nodes.exprs);
}

}  // namespace ethos::test
