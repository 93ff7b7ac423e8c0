#include "api/decision_tests.hpp"

#include <charconv>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <string_view>

#include "api/strict_json.hpp"
#include "ethos/json.hpp"
#include "grammar/wording.hpp"

namespace ethos::decision_tests {

namespace {

using Json = nlohmann::json;
using Ordered = nlohmann::ordered_json;   // a file's keys in the order written: expectations are reported so

// RFC 6901: ~ is ~0, / is ~1.
std::string pointer_token(const std::string& key) {
    std::string out;
    for (const char c : key) out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    return out;
}

Json plain(const Ordered& j) { return Json::parse(j.dump()); }

struct At {
    std::uint32_t line = 1, column = 1;
};

// Where each value of valid JSON text begins, by its JSON pointer ("" the whole, "/tests/0").
// Columns count bytes from 1.
class Positions {
public:
    explicit Positions(std::string_view text) : t_(text) { value(""); }
    At at(const std::string& pointer) const {
        const auto found = at_.find(pointer);
        return found == at_.end() ? At{} : found->second;
    }

private:
    std::string_view t_;
    std::size_t i_ = 0, line_start_ = 0;
    std::uint32_t line_ = 1;
    std::map<std::string, At> at_;

    bool more() const { return i_ < t_.size(); }
    void blank() {
        while (more() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) {
            if (t_[i_] == '\n') {
                ++line_;
                line_start_ = i_ + 1;
            }
            ++i_;
        }
    }
    // A string's text, its escapes undone (a \u escape is kept as written: no key of the format has one).
    std::string string() {
        std::string out;
        ++i_;
        while (more() && t_[i_] != '"') {
            if (t_[i_] == '\\' && i_ + 1 < t_.size()) {
                const char c = t_[++i_];
                out += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c == 'b' ? '\b' : c == 'f' ? '\f' : c == 'u' ? '\\' : c;
                if (c == 'u') out += 'u';
            } else {
                out += t_[i_];
            }
            ++i_;
        }
        ++i_;
        return out;
    }
    void value(const std::string& pointer) {
        blank();
        if (!more()) return;
        at_[pointer] = {line_, static_cast<std::uint32_t>(i_ - line_start_ + 1)};
        const char c = t_[i_];
        if (c == '{' || c == '[') {
            ++i_;
            blank();
            if (more() && (t_[i_] == '}' || t_[i_] == ']')) {
                ++i_;
                return;
            }
            for (std::size_t n = 0; more(); ++n) {
                blank();
                if (c == '{') {
                    const std::string key = string();
                    blank();
                    ++i_;   // ':'
                    value(pointer + "/" + pointer_token(key));
                } else {
                    value(pointer + "/" + std::to_string(n));
                }
                blank();
                if (more() && t_[i_] == ',') {
                    ++i_;
                    continue;
                }
                ++i_;   // '}' or ']'
                return;
            }
        } else if (c == '"') {
            string();
        } else {
            while (more() && t_[i_] != ',' && t_[i_] != ']' && t_[i_] != '}' && t_[i_] != ' ' && t_[i_] != '\t' && t_[i_] != '\n' &&
                   t_[i_] != '\r')
                ++i_;
        }
    }
};

std::string where(const std::string& path, At at) { return fmt::format("{}:{}:{}", path, at.line, at.column); }

// "line 3, column 5" out of nlohmann's message, when it says so.
std::optional<At> said_at(const std::string& message) {
    constexpr std::string_view line_word = "at line ", column_word = ", column ";
    const std::size_t l = message.find(line_word);
    if (l == std::string::npos) return std::nullopt;
    const char* p = message.data() + l + line_word.size();
    const char* end = message.data() + message.size();
    At at{};
    auto [after_line, e1] = std::from_chars(p, end, at.line);
    if (e1 != std::errc() || std::string_view(after_line, static_cast<std::size_t>(end - after_line)).substr(0, column_word.size()) != column_word)
        return std::nullopt;
    auto [after_column, e2] = std::from_chars(after_line + column_word.size(), end, at.column);
    if (e2 != std::errc()) return std::nullopt;
    return at;
}

std::string shown(const Json& v) { return v.dump(); }

// The field a pointer names, or none (nlohmann throws on an index beyond its integer range).
const Json* find(const Json& j, const Json::json_pointer& pointer) {
    try {
        return j.contains(pointer) ? &j.at(pointer) : nullptr;
    } catch (const Json::exception&) {
        return nullptr;
    }
}

}  // namespace

std::variant<File, Problem> read(const std::string& path, std::string_view text) {
    auto parsed = detail::parse_strict<Ordered>(text, detail::max_request_nesting);
    if (auto* e = std::get_if<detail::StrictJsonError>(&parsed)) {
        const std::optional<At> at = said_at(e->message);
        return Problem{"E0932", at ? where(path, *at) : path, e->message, "a decision test file is JSON (docs/testing.md)"};
    }
    const Ordered& j = std::get<Ordered>(parsed);
    const Positions positions(text);
    auto bad = [&](const std::string& pointer, const std::string& json_path, const std::string& message) {
        return Problem{"E0933", where(path, positions.at(pointer)), json_path.empty() ? message : json_path + ": " + message,
                       "the format is in docs/testing.md"};
    };
    if (!j.is_object()) return bad("", "", "expected an object with \"tests\" (and optionally \"policy\" and \"governor\")");
    File out;
    out.path = path;
    for (const auto& [key, value] : j.items()) {
        if (key != "policy" && key != "governor" && key != "tests")
            return bad("/" + key, key, "a decision test file has no such key; it has \"policy\", \"governor\" and \"tests\"");
        if (key != "tests" && (!value.is_string() || value.get<std::string>().empty()))
            return bad("/" + key, key, "expected a non-empty string");
    }
    if (j.contains("policy")) out.policy = (std::filesystem::path(path).parent_path() / j["policy"].get<std::string>()).lexically_normal();
    if (j.contains("governor")) out.governor = j["governor"].get<std::string>();
    if (!j.contains("tests")) return bad("", "", "expected the key \"tests\": an array of tests");
    const Ordered& tests = j["tests"];
    if (!tests.is_array()) return bad("/tests", "tests", "expected an array of tests");
    for (std::size_t i = 0; i < tests.size(); ++i) {
        const Ordered& t = tests[i];
        const std::string p = fmt::format("/tests/{}", i), jp = fmt::format("tests[{}]", i);
        if (!t.is_object()) return bad(p, jp, "expected an object with \"request\" and \"expect\" (and optionally \"name\")");
        Test test;
        test.name = fmt::format("test {}", i + 1);
        for (const auto& [key, value] : t.items()) {
            if (key == "name") {
                if (!value.is_string() || value.get<std::string>().empty()) return bad(p + "/name", jp + ".name", "expected a non-empty string");
                test.name = value.get<std::string>();
            } else if (key != "request" && key != "expect") {
                return bad(p + "/" + key, jp + "." + key, "a test has no such key; it has \"name\", \"request\" and \"expect\"");
            }
        }
        if (!t.contains("request")) return bad(p, jp, "expected the key \"request\": what `ethos decide` reads");
        if (!t["request"].is_object()) return bad(p + "/request", jp + ".request", "expected an object: what `ethos decide` reads");
        test.request = plain(t["request"]);
        test.request.erase("policy");   // `ethos serve` reads it; the file names its own
        test.line = positions.at(p + "/request").line;
        if (!t.contains("expect")) return bad(p, jp, "expected the key \"expect\": the fields of the decision and their values");
        const Ordered& expect = t["expect"];
        if (!expect.is_object() || expect.empty())
            return bad(p + "/expect", jp + ".expect", "expected an object of at least one field of the decision and its value");
        for (const auto& [field, value] : expect.items()) {
            Expectation e;
            e.field = field;
            e.expected = plain(value);
            e.line = positions.at(p + "/expect/" + pointer_token(field)).line;
            const std::string pointer = field == "executed" || field == "recommended" ? "/" + field : field;
            std::optional<Json::json_pointer> parsed_pointer;
            if (pointer.starts_with('/')) {
                try {
                    parsed_pointer = Json::json_pointer(pointer);
                } catch (const Json::exception&) {   // nlohmann says a pointer is malformed only by an exception
                }
            }
            if (!parsed_pointer) {
                Problem problem = bad(p + "/expect/" + pointer_token(field), jp + ".expect", fmt::format("`{}` is neither `executed`, `recommended` nor a JSON pointer "
                                                                                 "(RFC 6901) into the decision, such as `/candidates/0/desirability`", field));
                problem.code = "E0934";
                return problem;
            }
            e.pointer = *parsed_pointer;
            test.expect.push_back(std::move(e));
        }
        out.tests.push_back(std::move(test));
    }
    return out;
}

std::variant<std::vector<std::string>, Problem> check(const File& file, const Test& test, Decider& decider) {
    const std::string at = fmt::format("{}:{}", file.path, test.line);
    auto request = read_request(decider.policy(), test.request);
    if (!request) return Problem{"E0935", at, "the policy refuses the request: request." + request.error().message, {}};
    if (Status done = decider.decide(request->blackboard, request->candidates, request->character); !done)
        return Problem{"E0935", at, "the policy refuses the request: request." + done.error().message, {}};
    const nlohmann::ordered_json decided = to_json(decider.decision());
    const Json decision = Json::parse(decided.dump());   // compared as plain JSON: the order of keys does not matter
    std::vector<std::string> failed;
    for (const Expectation& e : test.expect) {
        const Json* actual = find(decision, e.pointer);
        if (actual && *actual == e.expected) continue;
        failed.push_back(fmt::format("  {}: {}: expected {}, actual {}", at, e.field, shown(e.expected),
                                     actual ? shown(*actual) : "nothing: the decision has no such field"));
    }
    return failed;
}

std::variant<nlohmann::ordered_json, Problem> record(const std::string& log, std::string_view text, std::optional<std::size_t> only) {
    nlohmann::ordered_json tests = nlohmann::ordered_json::array();
    std::string governor;
    std::size_t number = 0;
    bool found = false;
    for (std::size_t start = 0; start < text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line = text.substr(start, end - start);
        start = end + 1;
        ++number;
        if (only && number != *only) continue;
        found = true;
        const std::string at = fmt::format("{}:{}", log, number);
        auto bad = [&](const std::string& message) {
            return Problem{"E0937", at, message, "a decision log holds one JSON object per line (docs/serve.md)"};
        };
        if (line.find_first_not_of(" \t\r") == std::string_view::npos) {
            if (only) return bad("the line is empty: no decision is logged there");
            continue;
        }
        auto parsed = detail::parse_strict<nlohmann::ordered_json>(line, detail::max_request_nesting);
        if (auto* e = std::get_if<detail::StrictJsonError>(&parsed)) {
            Problem problem = bad(e->message);
            if (const std::optional<At> in_line = said_at(e->message)) problem.where += fmt::format(":{}", in_line->column);
            return problem;
        }
        const nlohmann::ordered_json& j = std::get<nlohmann::ordered_json>(parsed);
        if (!j.is_object()) return bad("expected an object: a logged decision");
        for (const char* key : {"request", "executed", "recommended"})
            if (!j.contains(key)) return bad(fmt::format("a logged decision has the key \"{}\"; this line has none", key));
        if (!j["request"].is_object()) return bad("request: expected an object, the decide request as logged");
        if (!j["executed"].is_string()) return bad("executed: expected a string, the behaviour executed");
        if (!j["recommended"].is_array()) return bad("recommended: expected an array, the behaviours recommended");
        if (j.contains("governor")) {
            if (!j["governor"].is_string()) return bad("governor: expected a string, the governor's name");
            const std::string g = j["governor"].get<std::string>();
            if (!governor.empty() && g != governor)
                return bad(fmt::format("governor: `{}`, where an earlier line has `{}`: a decision test file is for one governor; record "
                                       "each line by its number (LOG:LINE)", g, governor));
            governor = g;
        }
        nlohmann::ordered_json request = j["request"];
        request.erase("policy");
        std::string name = at;
        if (j.contains("time") && j["time"].is_string()) name += " (" + j["time"].get<std::string>() + ")";
        tests.push_back({{"name", name}, {"request", request}, {"expect", {{"executed", j["executed"]}, {"recommended", j["recommended"]}}}});
    }
    if (only && !found)
        return Problem{"E0937", fmt::format("{}:{}", log, *only), fmt::format("there is no line {}: the log has {}", *only, plural(number, "line")), {}};
    if (tests.empty()) return Problem{"E0937", log, "the log holds no decision", {}};
    nlohmann::ordered_json out;
    if (!governor.empty()) out["governor"] = governor;
    out["tests"] = std::move(tests);
    return out;
}

}  // namespace ethos::decision_tests
