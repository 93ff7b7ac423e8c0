// Limits that hold under attack (issue 6): the ones too large to keep as fixture files, built in
// a temporary folder and run through the command line. Each is a clear, positioned error with
// exit code 2, never a stack overflow or an exhausted memory. (The smaller limits are golden
// files: nesting depth in tests/diagnostics/nested_parens_100.policy, definition depth in
// long_def_chain.policy, step counts in tests/run/steps_*.args, the case count in knowledge_test.)
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include <fmt/format.h>

#include "engine/graph/evaluator.hpp"
#include "golden.hpp"
#include "grammar/parser.hpp"

namespace ethos::test {
namespace {

namespace fs = std::filesystem;

struct Folder {
    fs::path path;
    explicit Folder(const std::string& name) : path(fs::temp_directory_path() / ("ethos_limits_" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path / name, std::ios::binary) << text; }
};

// A valid policy file of exactly `bytes` bytes: comment lines.
std::string comments(std::size_t bytes) {
    const std::string line = "// " + std::string(76, 'x') + "\n";
    std::string text;
    text.reserve(bytes);
    while (text.size() + line.size() <= bytes) text += line;
    text += std::string(bytes - text.size(), '\n');
    return text;
}

// The decision governor of tests/governor/branches.policy, with its wellbeing utility computed
// through `defs` definitions, each adding `height` operations to the one before, declared before
// the value (so the checker meets them in order) or after it (so it meets them through it).
std::string deep_policy(int defs, int height, bool defs_first) {
    std::string chain = "def d0: number = 0.0;\n";
    for (int i = 1; i < defs; ++i) {
        std::string e = fmt::format("d{}", i - 1);
        for (int k = 0; k < height; ++k) e += " + 0.0";
        chain += fmt::format("def d{}: number = {};\n", i, e);
    }
    std::string policy = read_file(source_dir() / "tests" / "governor" / "branches.policy");
    const std::string utility = "utility: u_wellbeing;";
    policy.replace(policy.find(utility), utility.size(), fmt::format("utility: u_wellbeing + d{};", defs - 1));
    if (!defs_first) return policy + chain;
    const std::size_t at = policy.find("behaviour act");
    return policy.substr(0, at) + chain + policy.substr(at);
}

const char* const request =
    R"({"character": "middling", "candidates": ["act"], "blackboard": {"scenario": "accept_autonomy", "broken": false,
        "u_autonomy": 0.5, "u_wellbeing": 0.5, "risk": 0.0, "level": 1.0}})";

}  // namespace

// Found while writing these tests: 199 definitions of 390 operations each were within every
// limit of the day and overflowed the stack (in the checker, or in the compiler when the
// definitions came first). Depth is now counted through the definitions an expression uses.
TEST_CASE("limits: expressions nest at most 1000 deep, counted through the definitions they use (E0333)") {
    Folder dir("depth");
    dir.write("branches.csv", read_file(source_dir() / "tests" / "governor" / "branches.csv"));
    dir.write("in.json", request);
    dir.write("through.policy", deep_policy(199, 390, false));
    const Run through = run_ethos(dir.path, "decide through.policy --input in.json");
    INFO(through.output.substr(0, 400));
    CHECK(through.exit_code == 2);
    CHECK(through.output.find("through.policy:268:20: error[E0333]: expressions and the definitions they use nest more than 1000 deep here "
                              "(`d198` → `d197` → …)\n") == 0);
    dir.write("ordered.policy", deep_policy(199, 390, true));
    const Run ordered = run_ethos(dir.path, "decide ordered.policy --input in.json");
    INFO(ordered.output.substr(0, 400));
    CHECK(ordered.exit_code == 2);
    CHECK(ordered.output.find("ordered.policy:22:18: error[E0333]: expressions and the definitions they use nest more than 1000 deep here\n") == 0);
    // Just under the limit, the governor compiles and decides.
    dir.write("near.policy", deep_policy(4, 330, true));
    const Run near = run_ethos(dir.path, "decide near.policy --input in.json");
    CHECK(near.exit_code == 0);
    CHECK(near.output.find("decision: act") == 0);
}

// The evaluator's own bound, for graphs built by other means than the compiler: a fault, not a
// stack overflow.
TEST_CASE("limits: evaluation deeper than the evaluator's bound is a fault") {
    graph::Program p;
    graph::Node zero;
    zero.constant = graph::Value::of_number(0.0);
    p.graph.add(zero);
    for (std::uint32_t i = 1; i <= graph::Evaluator::max_depth + 10; ++i) {
        graph::Node n;
        n.op = graph::Op::neg;
        n.a = i - 1;
        p.graph.add(n);
    }
    graph::Evaluator eval(p);
    eval.begin_decision({}, {});
    (void)eval.eval(static_cast<graph::NodeId>(p.graph.nodes.size() - 1));
    REQUIRE(eval.fault());
    // The count, or under the sanitizers (whose frames are several times larger) the stack budget.
    const std::string& message = eval.fault()->message;
    CHECK((message == "the evaluation nests more than 2000 deep" || message == "the evaluation nests too deep for the stack (3 MiB)"));
    eval.clear_fault();
    CHECK(eval.eval(100).as_double() == 0.0);   // a shallower chain is evaluated, by the same evaluator
    CHECK_FALSE(eval.fault());
}

TEST_CASE("limits: the files of one program may hold 8 MiB together") {
    Folder dir("program_bytes");
    for (const char* name : {"a.policy", "b.policy", "c.policy"}) dir.write(name, comments(3u << 20));
    dir.write("root.policy", "import \"a.policy\";\nimport \"b.policy\";\nimport \"c.policy\";\n");
    const Run r = run_ethos(dir.path, "check root.policy");
    CHECK(r.exit_code == 2);
    CHECK(r.output == fmt::format("root.policy:3:8: error[E0205]: cannot read `c.policy`: with its 3145728 bytes the program's files "
                                  "would hold 9437241 bytes together; the limit is 8388608 bytes (8 MiB)\n"
                                  "    3 | import \"c.policy\";\n"
                                  "      |        ^^^^^^^^^^\n"
                                  "  help: a policy with its imports is normally a few kilobytes\n"
                                  "ethos: 1 error and 0 warnings checking 1 file\n"));
}

TEST_CASE("limits: the parser refuses a text over 4 MiB however it was read (E0001)") {
    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t file = sources.add("big.policy", comments((4u << 20) + 1));
    CHECK_FALSE(parse_module(sources, file, diags));
    std::string text;
    for (const auto& d : diags.sorted(sources)) text += render_text(d, sources);
    CHECK(text == "big.policy: error[E0001]: file is 4194305 bytes; the limit is 4194304 bytes (4 MiB)\n");
}

TEST_CASE("limits: a blackboard file may be 4 MiB and not a byte more") {
    Folder dir("blackboard");
    const std::string request = R"({"character": "trusting", "candidates": ["open_door"],
        "blackboard": {"visitor": "stranger", "hour": 23, "asked_to_open": true}})";
    const std::size_t limit = 4u << 20;
    dir.write("at.json", request + std::string(limit - request.size(), ' '));
    dir.write("over.json", request + std::string(limit - request.size() + 1, ' '));
    const std::string policy = (source_dir() / "tests" / "decide" / "door.policy").string();
    const Run at = run_ethos(dir.path, "decide '" + policy + "' --input at.json");
    CHECK(at.exit_code == 0);
    CHECK(at.output.find("decision: ") == 0);
    const Run over = run_ethos(dir.path, "decide '" + policy + "' --input over.json");
    CHECK(over.exit_code == 2);
    CHECK(over.output == "over.json: error[E0910]: cannot read the blackboard: it is 4194305 bytes; the limit is 4194304 bytes (4 MiB)\n");
}

TEST_CASE("limits: a program may have at most 256 files") {
    Folder dir("modules");
    std::string root;
    for (int i = 1; i <= 256; ++i) {
        dir.write(fmt::format("m{}.policy", i), fmt::format("def d{}: number = {};\n", i, i));
        root += fmt::format("import \"m{}.policy\";\n", i);
    }
    dir.write("root.policy", root);
    const Run r = run_ethos(dir.path, "check root.policy");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("root.policy:256:8: error[E0204]: a program may have at most 256 files\n") == 0);
}

TEST_CASE("limits: a 4 MiB file of definitions is checked in bounded time and memory") {
    Folder dir("definitions");
    std::string text;
    for (int i = 0; text.size() < (4u << 20) - 64; ++i) text += fmt::format("def d{}: number = {};\n", i, i);
    dir.write("many.policy", text);
    const Run r = run_ethos(dir.path, "check many.policy");
    CHECK(r.exit_code == 0);   // unused definitions are not warned about in a root policy file
}

}  // namespace ethos::test

namespace ethos::test {

// Issue 15, class 5: a FIFO (or a device) never blocks a reader, whatever ethos reads — a
// blackboard, a case base, a project file, an import — since every reader goes through one
// function (grammar/read_file.hpp).
TEST_CASE("limits: a FIFO given as a blackboard, a case base, a project file or an import is refused, not waited on") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ethos-fifo-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::filesystem::path fifo = dir / "pipe.json";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const std::string policy = (source_dir() / "tests" / "decide" / "door.policy").string();
    const Run input = run_ethos(dir, "decide '" + policy + "' --input pipe.json");
    CHECK(input.output == "pipe.json: error[E0910]: cannot read the blackboard: it is not a regular file\n");
    CHECK(input.exit_code == 2);
    std::filesystem::rename(fifo, dir / "pipe.csv");
    const Run cases = run_ethos(dir, "decide '" + policy + "' --input '" + (source_dir() / "tests/decide/stranger_at_night.json").string() +
                                         "' --kb pipe.csv");
    CHECK(cases.output == "pipe.csv: error[E0920]: cannot read the case base: it is not a regular file\n");
    CHECK(cases.exit_code == 2);
    std::filesystem::rename(dir / "pipe.csv", dir / "ethos.toml");
    const Run project = run_ethos(dir, "table");
    CHECK(project.output.find("ethos.toml: error[E0806]: cannot read the project file: it is not a regular file") != std::string::npos);
    CHECK(project.exit_code == 2);
    std::filesystem::rename(dir / "ethos.toml", dir / "pipe.policy");
    {
        std::ofstream(dir / "root.policy") << "import \"pipe.policy\";\n";
    }
    const Run import = run_ethos(dir, "check root.policy");
    CHECK(import.output.find("cannot read `pipe.policy`: it is not a regular file") != std::string::npos);
    CHECK(import.exit_code == 2);
    std::filesystem::remove_all(dir);
}

}  // namespace ethos::test
