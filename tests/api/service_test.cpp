// ethos::Service and ethos::Session: the JSON-RPC protocol of `ethos serve` without a transport.
// Every error answer is checked on its exact text; decisions against a Decider of the same policy.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "ethos/ethos.hpp"
#include "ethos/json.hpp"
#include "ethos/service.hpp"
#include "tests/api/support.hpp"

namespace {

using namespace ethos;
using nlohmann::json;
namespace fs = std::filesystem;

fs::path door() { return api_test::source_dir() / "tests/decide/door.policy"; }

Service start(std::vector<fs::path> policies, std::size_t max_line = 1u << 20) {
    ServiceOptions options;
    options.policies = std::move(policies);
    options.max_line_bytes = max_line;
    Loaded<Service> s = Service::start(options);
    REQUIRE_MESSAGE(s.ok(), s.text());
    return *s.value;
}

const std::string stranger =
    R"j({"character": "careful", "candidates": ["open_door", "keep_closed", "ask_resident"], "blackboard": {"visitor": "stranger", "hour": 23, "asked_to_open": true}})j";

std::string call(const std::string& method, const std::string& params, const std::string& id = "1") {
    return R"j({"jsonrpc": "2.0", "id": )j" + id + R"j(, "method": ")j" + method + '"' + (params.empty() ? "" : R"j(, "params": )j" + params) + "}";
}

// A folder with a copy of door.policy and its case base, to edit under a running service.
struct Copy {
    fs::path dir = fs::temp_directory_path() / ("ethos_service_test_" + std::to_string(::getpid()));
    Copy() {
        fs::remove_all(dir);
        fs::create_directories(dir);
        fs::copy_file(door(), dir / "door.policy");
        fs::copy_file(door().parent_path() / "door_cases.csv", dir / "door_cases.csv");
    }
    ~Copy() { fs::remove_all(dir); }
    fs::path policy() const { return dir / "door.policy"; }
    void replace(const std::string& file, const std::string& from, const std::string& to) const {
        std::string text = api_test::read_text(dir / file);
        const auto at = text.find(from);
        REQUIRE_MESSAGE(at != std::string::npos, from);
        text.replace(at, from.size(), to);
        std::ofstream(dir / file, std::ios::binary) << text;
    }
};

}  // namespace

TEST_CASE("serve: a decide request is answered with the decision of `ethos decide`, the policy's name and its digest") {
    const Service service = start({door()});
    Session session(service);
    const json answer = json::parse(session.answer(call("decide", stranger)));
    const Loaded<Policy> policy = Policy::load(door());
    REQUIRE(policy.ok());
    auto request = parse_request(*policy.value, stranger);
    REQUIRE(request.ok());
    Decider decider(*policy.value);
    REQUIRE(decider.decide(request->blackboard, request->candidates, request->character).ok());
    CHECK(answer["jsonrpc"] == "2.0");
    CHECK(answer["id"] == 1);
    CHECK(answer["result"]["policy"] == "door");
    CHECK(answer["result"]["digest"] == policy.value->digest());
    CHECK(answer["result"]["decision"] == json::parse(to_json(decider.decision()).dump()));
    CHECK(service.stats().decisions == 1);
}

TEST_CASE("serve: a policy's digest is SHA-256 of its sources and case base, the same at every load") {
    const Loaded<Policy> a = Policy::load(door()), b = Policy::load(door());
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(a.value->digest().size() == 7 + 64);
    CHECK(a.value->digest().starts_with("sha256:"));
    CHECK(a.value->digest() == b.value->digest());
    Copy copy;
    const Loaded<Policy> moved = Policy::load(copy.policy());
    REQUIRE(moved.ok());
    CHECK(moved.value->digest() != a.value->digest());   // the file names are part of it
    copy.replace("door_cases.csv", "\n", "\n\n");         // a blank line: the same cases, other bytes
    const Loaded<Policy> cases_changed = Policy::load(copy.policy());
    REQUIRE(cases_changed.ok());
    CHECK(cases_changed.value->digest() != moved.value->digest());
}

TEST_CASE("serve: malformed lines are answered with JSON-RPC's error codes and exact messages") {
    const Service service = start({door()}, 256);
    Session session(service);
    auto error_of = [&](const std::string& line) { return session.answer(line); };
    CHECK(error_of("{\"jsonrpc\": ") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32700,"message":"not valid JSON: parse error at line 1, column 12: syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal"}})j");
    CHECK(error_of("[1e400]") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32700,"message":"not valid JSON: parse error at line 1, column 6: number overflow parsing '1e400' (beyond the range of a double)"}})j");
    CHECK(error_of("42") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"expected a JSON-RPC 2.0 request: an object with \"jsonrpc\": \"2.0\" and \"method\""}})j");
    CHECK(error_of(R"j({"id": 3, "method": "ping"})j") ==
          R"j({"jsonrpc":"2.0","id":3,"error":{"code":-32600,"message":"jsonrpc: expected \"2.0\""}})j");
    CHECK(error_of(R"j({"jsonrpc": "2.0", "id": 4, "method": "ping", "param": {}})j") ==
          R"j({"jsonrpc":"2.0","id":4,"error":{"code":-32600,"message":"unknown member \"param\"; a request has \"jsonrpc\", \"id\", \"method\" and \"params\""}})j");
    CHECK(error_of(R"j({"jsonrpc": "2.0", "id": [5], "method": "ping"})j") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"id: expected a string, an integer or null"}})j");
    CHECK(error_of(R"j({"jsonrpc": "2.0", "id": "a", "method": 7})j") ==
          R"j({"jsonrpc":"2.0","id":"a","error":{"code":-32600,"message":"method: expected the method's name, a string"}})j");
    CHECK(error_of(call("decid", "")) ==
          R"j({"jsonrpc":"2.0","id":1,"error":{"code":-32601,"message":"there is no method `decid`; the methods are decide, schema, reload, ping, stats (did you mean `decide`?)"}})j");
    CHECK(error_of(call("ping", "[1]")) ==
          R"j({"jsonrpc":"2.0","id":1,"error":{"code":-32602,"message":"params: expected an object (ethos takes parameters by name)"}})j");
    CHECK(error_of(call("ping", R"j({"x": 1})j")) ==
          R"j({"jsonrpc":"2.0","id":1,"error":{"code":-32602,"message":"params: `ping` takes no parameters"}})j");
    CHECK(error_of(call("schema", R"j({"governor": "door"})j")) ==
          R"j({"jsonrpc":"2.0","id":1,"error":{"code":-32602,"message":"params: unknown key \"governor\"; `schema` takes only \"policy\""}})j");
    CHECK(error_of(std::string(300, ' ') + "{}") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32000,"message":"the line is longer than the limit of 256 bytes (--max-line-bytes); it is skipped"}})j");
    CHECK(error_of("[]") == R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"an empty batch: expected at least one request"}})j");
    CHECK(error_of(R"j(["[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\"["])j") ==
          R"j([{"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"expected a JSON-RPC 2.0 request: an object with \"jsonrpc\": \"2.0\" and \"method\""}}])j");
    // The limit counts the line as sent, its \r included: 256 bytes are read, 257 are not.
    CHECK(json::parse(error_of(std::string(253, ' ') + "{}\r\n"))["error"]["code"] == -32600);
    CHECK(json::parse(error_of(std::string(254, ' ') + "{}\r\n"))["error"]["code"] == -32000);
    CHECK(service.stats().errors == 16);
}

TEST_CASE("serve: a number beyond the double range is placed at its line and column, as every parse error is") {
    const Service service = start({door()});
    Session session(service);
    auto message = [&](const std::string& line) { return json::parse(session.answer(line))["error"]["message"].get<std::string>(); };
    // The first number so written outside a string is the one the parser stopped at.
    CHECK(message(R"j({"jsonrpc": "2.0", "id": "1e400", "method": "ping", "params": {"a": 1e400}})j") ==
          "not valid JSON: parse error at line 1, column 73: number overflow parsing '1e400' (beyond the range of a double)");
    CHECK(message("[1,\n -2e999]") == "not valid JSON: parse error at line 2, column 7: number overflow parsing '-2e999' (beyond the range of a double)");
    // An integer of 400 digits is read as a double, beyond its range: the token is shown cut short.
    CHECK(message("[" + std::string(400, '9') + "]") ==
          "not valid JSON: parse error at line 1, column 401: number overflow parsing '" + std::string(120, '9') + "…' (beyond the range of a double)");
}

TEST_CASE("serve: a name or key a client sends is shown cut short after 120 bytes in the error that echoes it") {
    const Service service = start({door()});
    Session session(service);
    auto message = [&](const std::string& line) { return json::parse(session.answer(line))["error"]["message"].get<std::string>(); };
    const std::string long_name(100000, 'x'), shown = std::string(120, 'x') + "…";
    CHECK(message(call(long_name, "")) == "there is no method `" + shown + "`; the methods are decide, schema, reload, ping, stats");
    // Not inside a UTF-8 sequence: 119 bytes of x, then é (two bytes) would pass 120.
    CHECK(message(call(std::string(119, 'x') + "\u00e9\u00e9", "")) ==
          "there is no method `" + std::string(119, 'x') + "…`; the methods are decide, schema, reload, ping, stats");
    CHECK(message(R"j({"jsonrpc": "2.0", "id": 1, "method": "ping", ")j" + long_name + R"j(": 1})j") ==
          "unknown member \"" + shown + "\"; a request has \"jsonrpc\", \"id\", \"method\" and \"params\"");
    CHECK(message(call("schema", R"j({")j" + long_name + R"j(": 1})j")) == "params: unknown key \"" + shown + "\"; `schema` takes only \"policy\"");
    CHECK(message(call("schema", R"j({"policy": ")j" + long_name + R"j("})j")) ==
          "params.policy: this server serves no policy `" + shown + "`; it serves door");
    CHECK(message(call("schema", R"j({"policy": [")j" + long_name + R"j("]})j")) ==
          "params.policy: expected a policy's name (door), got [\"" + std::string(118, 'x') + "…");
    CHECK(message(R"j({"jsonrpc": "2.0", "id": 1, "method": "ping", ")j" + long_name + R"j(": 1, ")j" + long_name + R"j(": 2})j") ==
          "the key \"" + shown + "\" is given twice");
    std::string request = stranger;
    request.replace(request.find("\"careful\""), 9, '"' + long_name + '"');
    CHECK(message(call("decide", request)) == "params.character: there is no character `" + shown + "`; the policy has careful, trusting");
    request = stranger;
    request.insert(request.find("\"hour\""), '"' + long_name + "\": 1, ");
    CHECK(message(call("decide", request)) == "params.blackboard: the policy has no input `" + shown + "`");
    request = stranger;
    request.insert(request.find("\"candidates\""), '"' + long_name + "\": 1, ");
    CHECK(message(call("decide", request)) == "params: unknown key \"" + shown + "\"; expected \"character\", \"candidates\" and \"blackboard\"");
}

TEST_CASE("serve: a reload that renames a governor says so, as a warning naming the old name and the new") {
    Copy copy;
    const Service service = start({copy.policy()});
    Session session(service);
    copy.replace("door.policy", "governor door {", "governor front_door {");
    const json reloaded = json::parse(session.answer(call("reload", "")));
    REQUIRE(reloaded["result"]["policies"].size() == 1);
    CHECK(reloaded["result"]["policies"][0]["name"] == "front_door");
    CHECK(reloaded["result"]["policies"][0]["renamed_from"] == "door");
    CHECK(reloaded["result"]["warnings"] ==
          json::array({"the governor of " + copy.policy().string() + " is now `front_door`, no longer `door`: a request that names `door` is refused from now on"}));
    CHECK(json::parse(session.answer(call("schema", R"j({"policy": "door"})j")))["error"]["message"] ==
          "params.policy: this server serves no policy `door`; it serves front_door");
    // Reloaded again without a change: no warning.
    const json again = json::parse(session.answer(call("reload", "")));
    CHECK(!again["result"].contains("warnings"));
    CHECK(!again["result"]["policies"][0].contains("renamed_from"));
    CHECK(again["result"]["policies"][0]["changed"] == false);
}

TEST_CASE("serve: a served policy that is not a regular file is refused, at the start and at a reload, without waiting on it") {
    Copy copy;
    const Service service = start({copy.policy()});
    Session session(service);
    fs::remove(copy.policy());
    REQUIRE(::mkfifo(copy.policy().c_str(), 0600) == 0);   // no writer: opening it to read would wait for ever
    const json failed = json::parse(session.answer(call("reload", "")));
    CHECK(failed["error"]["code"] == -32002);
    REQUIRE(failed["error"]["data"]["problems"].size() == 1);
    CHECK(failed["error"]["data"]["problems"][0]["message"] == "cannot read `" + copy.policy().string() + "`: it is not a regular file");
    ServiceOptions options;
    options.policies = {copy.policy()};
    const Loaded<Service> fifo = Service::start(options);
    CHECK(!fifo.ok());
    CHECK(fifo.text() == copy.policy().string() + ": error[E0200]: cannot read `" + copy.policy().string() + "`: it is not a regular file\n");
}

TEST_CASE("serve: a line nested too deep, or with a key given twice, is refused before it is read") {
    const Service service = start({door()});
    Session session(service);
    CHECK(session.answer(std::string(513, '[') + std::string(513, ']')) ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"the JSON nests arrays and objects more than 512 deep, the limit"}})j");
    CHECK(session.answer(R"j({"jsonrpc": "2.0", "id": 9, "method": "ping", "id": 10})j") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"the key \"id\" is given twice"}})j");
    std::string twice = stranger;
    twice.insert(twice.find("\"hour\""), R"j("hour": 3, )j");
    CHECK(json::parse(session.answer(call("decide", twice)))["error"]["message"] == "params.blackboard: the key \"hour\" is given twice");
    // Within the limit, a deep value reaches the decoder, which names where it is.
    std::string deep = stranger;
    deep.replace(deep.find("\"stranger\""), 10, std::string(100, '[') + std::string(100, ']'));
    CHECK(json::parse(session.answer(call("decide", deep)))["error"]["message"] ==
          "params.blackboard.visitor: expected a Visitor (known, stranger), got a value nested more than 64 levels deep");
}

TEST_CASE("serve: a decide request's problems name their JSON path under params") {
    const Service service = start({door()});
    Session session(service);
    auto message = [&](const std::string& params) { return json::parse(session.answer(call("decide", params)))["error"]["message"]; };
    CHECK(message(R"j({"character": "careful", "candidates": ["open_door"], "blackboard": {"visitor": "stranger", "hour": 24, "asked_to_open": true}})j") ==
          "params.blackboard.hour: 24 is outside its range [0, 23]");
    CHECK(message(R"j({"character": "careful", "candidates": ["open_door"], "blackboard": {"visitor": "stranger", "asked_to_open": true}})j") ==
          "params.blackboard: missing input `hour`");
    CHECK(message(R"j({"character": "careful", "candidates": ["dance"], "blackboard": {}})j") ==
          "params.candidates[0]: expected a behaviour (open_door, keep_closed, ask_resident), got \"dance\"");
    CHECK(message(R"j({"character": "careful", "candidates": ["open_door"], "blackboard": {}, "extra": 1})j") ==
          "params: unknown key \"extra\"; expected \"character\", \"candidates\" and \"blackboard\"");
    CHECK(message(R"j({"policy": "dor", "character": "careful", "candidates": ["open_door"], "blackboard": {}})j") ==
          "params.policy: this server serves no policy `dor`; it serves door (did you mean `door`?)");
    CHECK(message(R"j({"policy": 1})j") == "params.policy: expected a policy's name (door), got 1");
    CHECK(message("") == "params: expected an object with \"character\", \"candidates\" and \"blackboard\" (and \"policy\" when several are served)");
}

TEST_CASE("serve: notifications get no answer, and a batch is answered in order, without its notifications") {
    const Service service = start({door()});
    Session session(service);
    CHECK(session.answer(R"j({"jsonrpc": "2.0", "method": "ping"})j").empty());
    CHECK(session.answer("   \r").empty());
    CHECK(session.answer(R"j([{"jsonrpc": "2.0", "method": "ping"}])j").empty());
    const json batch = json::parse(session.answer("[" + call("ping", "", "1") + R"j(, {"jsonrpc": "2.0", "method": "ping"}, 3, )j" + call("nope", "", "\"b\"") + "]"));
    REQUIRE(batch.size() == 3);
    CHECK(batch[0]["id"] == 1);
    CHECK(batch[0]["result"]["policies"][0]["name"] == "door");
    CHECK(batch[1]["id"] == nullptr);
    CHECK(batch[1]["error"]["code"] == -32600);
    CHECK(batch[2]["id"] == "b");
    CHECK(batch[2]["error"]["code"] == -32601);
    // An invalid request is answered even without an id: its sender may be waiting.
    CHECK(json::parse(session.answer(R"j({"jsonrpc": "1.0", "method": "ping"})j"))["error"]["code"] == -32600);
}

TEST_CASE("serve: with several policies, a request names the one it is for") {
    const Service service = start({door(), api_test::source_dir() / "policies/facility.policy"});
    Session session(service);
    CHECK(json::parse(session.answer(call("decide", stranger)))["error"]["message"] ==
          "params.policy: this server serves door, facility_governor; name one");
    std::string named = stranger;
    named.insert(1, R"j("policy": "door", )j");
    CHECK(json::parse(session.answer(call("decide", named)))["result"]["policy"] == "door");
    const json schema = json::parse(session.answer(call("schema", R"j({"policy": "facility_governor"})j")))["result"];
    CHECK(schema["policy"] == "facility_governor");
    CHECK(schema["schema"]["properties"]["policy"]["const"] == "facility_governor");
    CHECK(schema["schema"]["properties"]["blackboard"]["properties"].contains("reminder"));

    ServiceOptions twice;
    twice.policies = {door(), door()};
    const Loaded<Service> refused = Service::start(twice);
    CHECK_FALSE(refused.ok());
    CHECK(refused.text() == door().string() + ": error: its governor `door` has the name of " + door().string() +
                                "'s; a server tells its policies apart by name\n");
}

TEST_CASE("serve: reload is all or none, and a session decides on the policy of its request's start") {
    Copy copy;
    const Service service = start({copy.policy()});
    Session session(service);
    const std::string before = service.policies()[0].digest;
    CHECK(json::parse(session.answer(call("decide", stranger)))["result"]["digest"] == before);

    copy.replace("door.policy", "safety: 8;", "safety: 1;");
    const json reloaded = json::parse(session.answer(call("reload", "")));
    const std::string after = reloaded["result"]["policies"][0]["digest"];
    CHECK(after != before);
    CHECK(reloaded["result"]["policies"][0]["changed"] == true);
    CHECK(json::parse(session.answer(call("decide", stranger)))["result"]["digest"] == after);

    copy.replace("door.policy", "safety: 1;", "safety: \"high\";");
    const json failed = json::parse(session.answer(call("reload", "")));
    CHECK(failed["error"]["code"] == -32002);
    CHECK(failed["error"]["message"] == "reload failed: 1 problem; the old policies stay");
    REQUIRE(failed["error"]["data"]["problems"].size() == 1);
    CHECK(failed["error"]["data"]["problems"][0]["file"] == copy.policy().string());
    CHECK(service.policies()[0].digest == after);
    CHECK(json::parse(session.answer(call("decide", stranger)))["result"]["digest"] == after);
    const ServiceStats stats = service.stats();
    CHECK(stats.reloads == 1);
    CHECK(stats.failed_reloads == 1);
    CHECK(stats.clients == 1);
}

TEST_CASE("serve: on_reload hears every reload, the method's and reload()'s, and on_decision gets each decision's log line before its answer") {
    Copy copy;
    ServiceOptions options;
    options.policies = {copy.policy()};
    std::vector<ReloadReport> reloads;
    std::vector<std::string> lines;
    bool refuse = false;
    options.on_reload = [&](const ReloadReport& r) { reloads.push_back(r); };
    options.on_decision = [&](std::string_view line) -> Status {
        if (refuse) return Error{"the disk is full"};
        lines.emplace_back(line);
        return {};
    };
    Loaded<Service> started = Service::start(options);
    REQUIRE_MESSAGE(started.ok(), started.text());
    const Service& service = *started.value;
    Session session(service, "unix#7");
    const std::string digest = service.policies()[0].digest;

    const json decided = json::parse(session.answer(call("decide", stranger.substr(0, stranger.size() - 1) + R"j(, "detail": "compact"})j", "5")));
    REQUIRE(lines.size() == 1);
    const json line = json::parse(lines[0]);
    std::vector<std::string> keys;
    const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(lines[0]);   // the keys in the line's order
    for (const auto& [key, value] : ordered.items()) keys.push_back(key);
    CHECK(keys == std::vector<std::string>{"time", "client", "governor", "digest", "request", "executed", "recommended", "decision"});
    CHECK(line["client"] == "unix#7");
    CHECK(line["governor"] == "door");
    CHECK(line["digest"] == digest);
    CHECK(line["request"] == json::parse(stranger));   // without "detail"
    CHECK(line["executed"] == decided["result"]["decision"]["executed"]);
    CHECK(line["decision"]["candidates"][0].contains("explanation"));                // the full decision, always
    CHECK(!decided["result"]["decision"]["candidates"][0].contains("explanation"));  // the compact answer
    CHECK(line["time"].get<std::string>().size() == 24);

    refuse = true;
    CHECK(session.answer(call("decide", stranger, "6")) ==
          R"j({"jsonrpc":"2.0","id":6,"error":{"code":-32003,"message":"the decision was made but could not be logged, and so is not given: the disk is full"}})j");
    CHECK(lines.size() == 1);

    copy.replace("door.policy", "governor door {", "governor front_door {");
    (void)session.answer(call("reload", ""));
    REQUIRE(reloads.size() == 1);
    CHECK(reloads[0].how == "method");
    CHECK(reloads[0].client == "unix#7");
    CHECK(reloads[0].ok);
    CHECK(reloads[0].before[0].name == "door");
    CHECK(reloads[0].after[0].name == "front_door");
    CHECK(reloads[0].after[0].renamed_from == "door");
    copy.replace("door.policy", "governor front_door {", "governor front_door { broken");
    CHECK(!service.reload("SIGHUP").ok());
    REQUIRE(reloads.size() == 2);
    CHECK(reloads[1].how == "SIGHUP");
    CHECK(reloads[1].client.empty());
    CHECK(!reloads[1].ok);
    CHECK(!reloads[1].problems.empty());
    CHECK(reloads[1].after[0].digest == reloads[0].after[0].digest);   // the old policy stays
    CHECK(log_time(std::chrono::system_clock::time_point(std::chrono::milliseconds(1798137600123))) == "2026-12-24T18:40:00.123Z");
}
