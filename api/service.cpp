// ethos/service.hpp: JSON-RPC 2.0 over the public API (docs/serve.md). A request is decoded by
// read_request, decided by a Decider of the client's own and answered with to_json: the same
// code as `ethos decide`, so that the two cannot disagree.
#include "ethos/service.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <optional>
#include <variant>

#include "api/pipeline.hpp"
#include "api/strict_json.hpp"
#include "ethos/json.hpp"
#include "grammar/suggest.hpp"
#include "grammar/utf8.hpp"
#include "grammar/wording.hpp"

namespace ethos {

using Json = nlohmann::ordered_json;

namespace detail {

// One generation of the served policies: immutable, shared by the requests that use it.
struct Served {
    struct Entry {
        Policy policy;
        std::string file;
    };
    std::vector<Entry> entries;

    const Entry* find(std::string_view name) const {
        for (const Entry& e : entries)
            if (e.policy.name() == name) return &e;
        return nullptr;
    }
};

struct ServiceData {
    ServiceOptions options;
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    mutable std::mutex mutex;                        // guards `served` (the pointer, not the policies)
    std::shared_ptr<const Served> served;
    mutable std::mutex reloading;                    // one reload at a time
    std::atomic<std::uint64_t> clients{0}, requests{0}, decisions{0}, errors{0}, reloads{0}, failed_reloads{0};

    std::shared_ptr<const Served> current() const {
        std::lock_guard lock(mutex);
        return served;
    }
};

}  // namespace detail

namespace {

using detail::Served;
using detail::ServiceData;

Loaded<std::shared_ptr<const Served>> load_all(const ServiceOptions& options) {
    Loaded<std::shared_ptr<const Served>> out;
    auto served = std::make_shared<Served>();
    if (options.policies.empty()) out.problems.push_back(pipeline::plain_problem("error: no policy to serve"));
    // Each is read again at every reload: a FIFO or a device there would block the server.
    LoadOptions load = options.load;
    load.regular_file_only = true;
    for (const std::filesystem::path& file : options.policies) {
        Loaded<Policy> policy = Policy::load(file, load);
        for (Problem& p : policy.problems) out.problems.push_back(std::move(p));
        out.unlisted += policy.unlisted;
        if (!policy) continue;
        if (const Served::Entry* twin = served->find(policy.value->name())) {
            out.problems.push_back(pipeline::plain_problem(
                fmt::format("{}: error: its governor `{}` has the name of {}'s; a server tells its policies apart by name", file.string(),
                            policy.value->name(), twin->file)));
            continue;
        }
        served->entries.push_back({std::move(*policy.value), file.string()});
    }
    for (const Problem& p : out.problems)
        if (p.severity == Severity::error) return out;
    out.value = std::move(served);
    return out;
}

std::vector<ServedPolicy> describe(const Served& served) {
    std::vector<ServedPolicy> out;
    for (const Served::Entry& e : served.entries) out.push_back({e.policy.name(), e.policy.digest(), e.file, {}});
    return out;
}

Json policies_json(const Served& served) {
    Json out = Json::array();
    for (const ServedPolicy& p : describe(served)) out.push_back({{"name", p.name}, {"digest", p.digest}, {"file", p.file}});
    return out;
}

std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// What answer_one gives back: a result or an error, for the request's id.
struct Failure {
    RpcError code;
    std::string message;
    Json data = nullptr;
};

Json error_object(const Failure& f) {
    Json e{{"code", static_cast<int>(f.code)}, {"message", f.message}};
    if (!f.data.is_null()) e["data"] = f.data;
    return e;
}

Json response(const Json& id, Json result) { return Json{{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}}; }
Json response(const Json& id, const Failure& f) { return Json{{"jsonrpc", "2.0"}, {"id", id}, {"error", error_object(f)}}; }

constexpr std::string_view methods[] = {"decide", "schema", "reload", "ping", "stats"};


// Loads every policy again; swaps them in only when all loaded. Tells on_reload what it did,
// `how` and for which client it was asked.
Loaded<std::vector<ServedPolicy>> reload_all(ServiceData& service, std::string_view how, std::string_view client) {
    std::lock_guard one_at_a_time(service.reloading);
    const std::shared_ptr<const Served> before = service.current();
    auto loaded = load_all(service.options);
    Loaded<std::vector<ServedPolicy>> out{std::nullopt, std::move(loaded.problems), loaded.unlisted};
    auto tell = [&] {
        if (!service.options.on_reload) return;
        ReloadReport report{std::string(how), std::string(client), describe(*before), out ? *out.value : describe(*before), out.ok(), out.problems,
                            out.unlisted};
        service.options.on_reload(report);
    };
    if (!loaded) {
        ++service.failed_reloads;
        tell();
        return out;
    }
    {
        std::lock_guard lock(service.mutex);
        service.served = *loaded.value;
    }
    ++service.reloads;
    out.value = describe(**loaded.value);
    // The same files in the same order, all or none: entry i is the same file before and after.
    for (std::size_t i = 0; i < out.value->size() && i < before->entries.size(); ++i)
        if (const std::string& old = before->entries[i].policy.name(); old != (*out.value)[i].name) (*out.value)[i].renamed_from = old;
    tell();
    return out;
}

ServiceStats stats_of(const ServiceData& s) {
    const std::chrono::duration<double> up = std::chrono::steady_clock::now() - s.started;
    return ServiceStats{up.count(), s.clients.load(), s.requests.load(), s.decisions.load(), s.errors.load(), s.reloads.load(),
                        s.failed_reloads.load()};
}

}  // namespace

struct detail::SessionData {
    std::shared_ptr<const Served> served;            // the generation these deciders belong to
    std::vector<std::optional<Decider>> deciders;    // aligned with its entries, made on first use

    Decider& at(const std::shared_ptr<const Served>& now, std::size_t i) {
        if (served != now) {
            served = now;
            deciders.clear();
            deciders.resize(now->entries.size());
        }
        if (!deciders[i]) deciders[i].emplace(now->entries[i].policy);
        return *deciders[i];
    }
};

namespace {

// A member of a JSON object, or null when it has none (or is no object).
const Json& member(const Json& j, std::string_view key) {
    static const Json none = nullptr;
    if (!j.is_object()) return none;
    const auto it = j.find(key);
    return it == j.end() ? none : *it;
}

// `"detail": "compact"`: the decision without its explanations — per candidate its action, its
// outcome (desirability and branch), the rules it breaks and its flags of unfamiliar ground, if
// any; every other member of the decision as it is (docs/serve.md).
Json compact(const Json& decision) {
    if (!decision.is_object()) return decision;
    Json out = Json::object();
    for (const auto& [key, value] : decision.items()) {
        if (key != "candidates" || !value.is_array()) {
            out[key] = value;
            continue;
        }
        Json candidates = Json::array();
        for (const Json& c : value) {
            Json brief{{"action", member(c, "action")}, {"desirability", member(c, "desirability")},
                       {"branch", member(member(c, "evaluation"), "branch")}, {"rules_broken", member(c, "rules_broken")}};
            // A robot that acts on compact answers must still learn that an opinion rests on
            // unfamiliar ground (docs/api.md §10): each flag's kind and feature, only when there
            // are flags; what the case base holds, and the message, are in the full decision.
            if (const Json& flags = member(member(c, "kb"), "unfamiliar"); flags.is_array()) {
                Json kinds = Json::array();
                for (const Json& f : flags) {
                    Json k{{"kind", member(f, "kind")}};
                    if (const Json& feature = member(f, "feature"); !feature.is_null()) k["feature"] = feature;
                    kinds.push_back(std::move(k));
                }
                brief["unfamiliar"] = std::move(kinds);
            }
            candidates.push_back(std::move(brief));
        }
        out[key] = std::move(candidates);
    }
    return out;
}

class Request {
public:
    Request(ServiceData& service, detail::SessionData& deciders, const Json& params, std::string_view client)
        : service_(service), deciders_(deciders), params_(params), client_(client), served_(service.current()) {}

    std::variant<Json, Failure> run(std::string_view method) {
        if (method == "decide") return decide();
        if (method == "schema") return schema();
        if (method == "reload") return reload();
        if (method == "ping") return ping();
        if (method == "stats") return stats();
        std::vector<std::string> names;
        for (std::string_view m : methods) names.emplace_back(m);
        std::string message = fmt::format("there is no {}; the methods are {}", ethos::named("method", cut_short(method)), fmt::join(methods, ", "));
        if (const std::string hint = did_you_mean(std::string(method), names); !hint.empty()) message += fmt::format(" ({})", hint);
        return Failure{RpcError::method_not_found, std::move(message)};
    }

private:
    static Failure bad_params(std::string message) { return Failure{RpcError::invalid_params, std::move(message)}; }

    std::optional<Failure> no_params(std::string_view method) const {
        if (params_.is_null() || (params_.is_object() && params_.empty())) return std::nullopt;
        return bad_params(fmt::format("params: `{}` takes no parameters", method));
    }

    // The entry a request's "policy" names; the only one when it names none.
    std::variant<std::size_t, Failure> chosen() const {
        const auto& entries = served_->entries;
        std::vector<std::string> names;
        for (const Served::Entry& e : entries) names.push_back(e.policy.name());
        const auto it = params_.find("policy");
        if (it == params_.end()) {
            if (entries.size() == 1) return std::size_t{0};
            return bad_params(fmt::format("params.policy: this server serves {}; name one", fmt::join(names, ", ")));
        }
        if (!it->is_string()) return bad_params(fmt::format("params.policy: expected a policy's name ({}), got {}", fmt::join(names, ", "), cut_short(dump(*it))));
        const std::string name = it->get<std::string>();
        for (std::size_t i = 0; i < entries.size(); ++i)
            if (entries[i].policy.name() == name) return i;
        std::string message = fmt::format("params.policy: this server serves no {}; it serves {}", ethos::named("policy", cut_short(name)), fmt::join(names, ", "));
        if (const std::string hint = did_you_mean(name, names); !hint.empty()) message += fmt::format(" ({})", hint);
        return bad_params(std::move(message));
    }

    Json named(std::size_t i) const {
        const Policy& p = served_->entries[i].policy;
        return Json{{"policy", p.name()}, {"digest", p.digest()}};
    }

    std::variant<Json, Failure> decide() {
        if (!params_.is_object())
            return bad_params("params: expected an object with \"character\", \"candidates\" and \"blackboard\" (and \"policy\" when several are served)");
        const auto which = chosen();
        if (const Failure* f = std::get_if<Failure>(&which)) return *f;
        const std::size_t i = std::get<std::size_t>(which);
        // read_request's own format: without "policy", and "detail", which says how much of the
        // decision to give back, not what to decide.
        Json asked = params_;
        asked.erase("policy");
        bool brief = false;
        if (const auto detail = asked.find("detail"); detail != asked.end()) {
            if (*detail != "full" && *detail != "compact")
                return bad_params(fmt::format("params.detail: expected \"full\" (the default) or \"compact\", got {}", cut_short(dump(*detail))));
            brief = *detail == "compact";
            asked.erase(detail);
        }
        // "seed", of the stated tie-break's random draws, is the decision's: not part of what
        // read_request reads, but kept in the logged request, which then replays alike.
        std::optional<std::string> seed;
        nlohmann::json request = asked;
        if (const auto s = request.find("seed"); s != request.end()) {
            if (!s->is_number_integer())
                return bad_params(fmt::format("params.seed: expected an integer (the seed of the tie-break's random draws), got {}", cut_short(dump(*s))));
            seed = s->dump();
            request.erase(s);
        }
        const Policy& policy = served_->entries[i].policy;
        auto decoded = read_request(policy, request);
        if (!decoded) return bad_params(in_params(decoded.error().message));
        Decider& decider = deciders_.at(served_, i);
        // Each request is seeded alone: a decider serves many requests, and one without "seed" has none.
        if (Status seeded = decider.set_seed(seed); !seeded) return bad_params("params.seed: " + seeded.error().message);
        if (Status done = decider.decide(decoded->blackboard, decoded->candidates, decoded->character); !done)
            return bad_params(in_params(done.error().message));
        Json decision = to_json(decider.decision());
        // The decision log's line (docs/serve.md §6): written before the answer is given, so that
        // every decision a client has is in the log.
        if (service_.options.on_decision) {
            const Json line{{"time", log_time()}, {"client", client_}, {"governor", policy.name()}, {"digest", policy.digest()},
                            {"request", asked}, {"executed", member(decision, "executed")}, {"recommended", member(decision, "recommended")},
                            {"decision", decision}};
            if (Status logged = service_.options.on_decision(dump(line)); !logged)
                return Failure{RpcError::decision_log_failed,
                               fmt::format("the decision was made but could not be logged, and so is not given: {}", logged.error().message)};
        }
        ++service_.decisions;
        Json out = named(i);
        out["decision"] = brief ? compact(decision) : std::move(decision);
        return out;
    }

    // read_request's messages begin with the path inside the request ("blackboard.hour: …").
    static std::string in_params(const std::string& message) {
        for (std::string_view key : {"character", "candidates", "blackboard"})
            if (message.starts_with(key) && message.size() > key.size() && (message[key.size()] == ':' || message[key.size()] == '.' ||
                                                                           message[key.size()] == '['))
                return "params." + message;
        return "params: " + message;
    }

    std::variant<Json, Failure> schema() {
        if (!params_.is_null() && !params_.is_object()) return bad_params("params: expected an object, with \"policy\" when several are served");
        if (params_.is_object())
            for (const auto& [key, value] : params_.items())
                if (key != "policy") return bad_params(fmt::format("params: unknown key \"{}\"; `schema` takes only \"policy\"", cut_short(key)));
        const auto which = chosen();
        if (const Failure* f = std::get_if<Failure>(&which)) return *f;
        const std::size_t i = std::get<std::size_t>(which);
        const Policy& policy = served_->entries[i].policy;
        Json schema = request_schema(policy);
        // The `decide` request's params: read_request's format, the policy it is for, and what
        // only a served decision has (decide() reads them).
        schema["properties"]["policy"] = Json{{"description", "the policy to decide with, by its governor's name (required when the server serves several)"},
                                              {"const", policy.name()}};
        schema["properties"]["detail"] = Json{{"description", "how much of the decision to give back: \"full\" (the default) or \"compact\""},
                                              {"enum", {"full", "compact"}}};
        schema["properties"]["seed"] = Json{{"description", "the seed of the stated tie-break's random draws, for this decision alone"},
                                            {"type", "integer"}};
        Json out = named(i);
        out["schema"] = std::move(schema);
        return out;
    }

    std::variant<Json, Failure> reload() {
        if (auto f = no_params("reload")) return *f;
        const std::vector<ServedPolicy> before = describe(*served_);
        auto reloaded = reload_all(service_, "method", client_);
        if (!reloaded) {
            Json problems = nlohmann::ordered_json::parse(problems_json(reloaded.problems));
            return Failure{RpcError::reload_failed,
                           fmt::format("reload failed: {}; the old policies stay", plural(reloaded.problems.size() + reloaded.unlisted, "problem")),
                           Json{{"problems", std::move(problems)}}};
        }
        Json policies = Json::array(), warnings = Json::array();
        for (const ServedPolicy& p : *reloaded.value) {
            bool changed = true;
            for (const ServedPolicy& old : before)
                if (old.name == p.name && old.digest == p.digest) changed = false;
            Json entry{{"name", p.name}, {"digest", p.digest}, {"file", p.file}, {"changed", changed}};
            if (!p.renamed_from.empty()) {
                entry["renamed_from"] = p.renamed_from;
                warnings.push_back(renamed_warning(p));
            }
            policies.push_back(std::move(entry));
        }
        Json out{{"policies", std::move(policies)}};
        if (!warnings.empty()) out["warnings"] = std::move(warnings);
        return out;
    }

    std::variant<Json, Failure> ping() {
        if (auto f = no_params("ping")) return *f;
        return Json{{"policies", policies_json(*served_)}};
    }

    std::variant<Json, Failure> stats() {
        if (auto f = no_params("stats")) return *f;
        const ServiceStats st = stats_of(service_);
        return Json{{"policies", policies_json(*served_)}, {"uptime_seconds", st.uptime_seconds}, {"clients", st.clients},
                    {"requests", st.requests}, {"decisions", st.decisions}, {"errors", st.errors}, {"reloads", st.reloads},
                    {"failed_reloads", st.failed_reloads}};
    }

    ServiceData& service_;
    detail::SessionData& deciders_;
    const Json& params_;
    std::string_view client_;
    std::shared_ptr<const Served> served_;   // held until answered: a reload does not pull it away
};

// What a request must be: {"jsonrpc": "2.0", "method": …, "params"?: …, "id"?: …}.
std::optional<Failure> malformed(const Json& j) {
    if (!j.is_object()) return Failure{RpcError::invalid_request, "expected a JSON-RPC 2.0 request: an object with \"jsonrpc\": \"2.0\" and \"method\""};
    for (const auto& [key, value] : j.items())
        if (key != "jsonrpc" && key != "id" && key != "method" && key != "params")
            return Failure{RpcError::invalid_request, fmt::format("unknown member \"{}\"; a request has \"jsonrpc\", \"id\", \"method\" and \"params\"", cut_short(key))};
    const auto version = j.find("jsonrpc");
    if (version == j.end() || *version != "2.0") return Failure{RpcError::invalid_request, "jsonrpc: expected \"2.0\""};
    if (const auto id = j.find("id"); id != j.end() && !id->is_string() && !id->is_number_integer() && !id->is_null()) {
        // nlohmann reads an integer beyond 64 bits as a double: say so, not that it is no integer.
        if (id->is_number_float() && std::isfinite(id->get<double>()) && std::trunc(id->get<double>()) == id->get<double>() &&
            (id->get<double>() >= 18446744073709551616.0 || id->get<double>() <= -9223372036854775808.0))
            return Failure{RpcError::invalid_request,
                           fmt::format("id: {} is outside the range of an integer id, {} to {}; send a larger id as a string", id->dump(),
                                       INT64_MIN, UINT64_MAX)};
        return Failure{RpcError::invalid_request, "id: expected a string, an integer or null"};
    }
    const auto method = j.find("method");
    if (method == j.end() || !method->is_string()) return Failure{RpcError::invalid_request, "method: expected the method's name, a string"};
    if (const auto params = j.find("params"); params != j.end() && !params->is_object())
        return Failure{RpcError::invalid_params, "params: expected an object (ethos takes parameters by name)"};
    return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Service

Service::Service(std::shared_ptr<detail::ServiceData> data) : data_(std::move(data)) {}

std::string log_time(std::chrono::system_clock::time_point t) {
    const auto ms = std::chrono::floor<std::chrono::milliseconds>(t.time_since_epoch()).count();
    const auto seconds = std::chrono::floor<std::chrono::seconds>(std::chrono::milliseconds(ms)).count();
    const std::time_t s = static_cast<std::time_t>(seconds);
    std::tm utc{};
    gmtime_r(&s, &utc);
    return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min,
                       utc.tm_sec, ms - seconds * 1000);
}

std::string renamed_warning(const ServedPolicy& p) {
    return fmt::format("the governor of {} is now `{}`, no longer `{}`: a request that names `{}` is refused from now on", p.file, p.name,
                       p.renamed_from, p.renamed_from);
}

Loaded<Service> Service::start(ServiceOptions options) {
    // A request is parsed, copied and destroyed by nlohmann, which recurse once per level: the
    // nesting a server allows is bounded (a million levels would take the stack).
    if (options.max_nesting < 1 || options.max_nesting > detail::max_request_nesting) {
        Loaded<Service> refused;
        refused.problems.push_back(pipeline::plain_problem(
            fmt::format("error: ServiceOptions::max_nesting is {}; it must be from 1 to {}, the deepest request ethos reads",
                        options.max_nesting, detail::max_request_nesting)));
        return refused;
    }
    auto data = std::make_shared<ServiceData>();
    data->options = std::move(options);
    auto loaded = load_all(data->options);
    Loaded<Service> out{std::nullopt, std::move(loaded.problems), loaded.unlisted};
    if (!loaded) return out;
    data->served = std::move(*loaded.value);
    out.value = Service(std::move(data));
    return out;
}

Loaded<std::vector<ServedPolicy>> Service::reload(std::string_view how) const { return reload_all(*data_, how, {}); }
std::vector<ServedPolicy> Service::policies() const { return describe(*data_->current()); }
ServiceStats Service::stats() const { return stats_of(*data_); }
const ServiceOptions& Service::options() const { return data_->options; }

std::string Service::error_line(RpcError code, std::string_view message) {
    return dump(response(nullptr, Failure{code, std::string(message)}));
}

// ---------------------------------------------------------------------------------------------
// Session

Session::Session(Service service, std::string client)
    : service_(std::move(service)), deciders_(std::make_unique<detail::SessionData>()), client_(std::move(client)) {
    ++service_.data_->clients;
}
Session::~Session() { --service_.data_->clients; }

std::string Session::too_long() {
    ServiceData& service = *service_.data_;
    ++service.requests;
    ++service.errors;
    return dump(response(nullptr, Failure{RpcError::line_too_long,
                                          fmt::format("the line is longer than the limit of {} bytes (--max-line-bytes); it is skipped",
                                                      service.options.max_line_bytes)}));
}

namespace {

// One request of a line (or of a batch): its answer, or nothing for a notification.
std::optional<Json> answer_one(ServiceData& service, detail::SessionData& deciders, const Json& j, std::string_view client) {
    ++service.requests;
    const bool notification = !j.is_object() || !j.contains("id");
    const Json id = j.is_object() && j.contains("id") && (j["id"].is_string() || j["id"].is_number_integer()) ? j["id"] : Json(nullptr);
    std::variant<Json, Failure> outcome;
    if (auto bad = malformed(j)) {
        outcome = std::move(*bad);
    } else {
        static const Json no_params = nullptr;
        const auto params = j.find("params");
        try {
            outcome = Request(service, deciders, params == j.end() ? no_params : *params, client).run(j["method"].get<std::string>());
        } catch (const std::bad_alloc&) {
            throw;
        } catch (const std::exception& e) {   // a bug: answered, and the server goes on
            outcome = Failure{RpcError::internal_error, fmt::format("internal error: {}", e.what())};
        }
    }
    if (const Failure* f = std::get_if<Failure>(&outcome)) {
        ++service.errors;
        // An invalid request is answered even without an id: the client may be waiting for it.
        if (notification && f->code != RpcError::invalid_request) return std::nullopt;
        return response(id, *f);
    }
    if (notification) return std::nullopt;
    return response(id, std::move(std::get<Json>(outcome)));
}

}  // namespace

namespace {

// The id of a request refused for a key given twice somewhere inside it: its own when it has
// one, at the top, that is not itself the key given twice (the line nests no deeper than allowed,
// or it would not have been read so far).
Json readable_id(std::string_view line, std::string_view why) {
    if (why.starts_with("the key \"id\" is given twice")) return nullptr;   // which one was meant is unknowable
    const Json j = Json::parse(line, nullptr, false);
    const Json& id = member(j, "id");
    return id.is_string() || id.is_number_integer() ? id : Json(nullptr);
}

}  // namespace

std::string Session::answer(std::string_view line) {
    ServiceData& service = *service_.data_;
    if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    // The limit counts the line as sent (without its \n), as a transport counts it on the wire.
    if (line.size() > service.options.max_line_bytes) return too_long();
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) return "";
    auto refuse = [&](RpcError code, std::string message, const Json& id = nullptr) {
        ++service.requests;
        ++service.errors;
        return dump(response(id, Failure{code, std::move(message)}));
    };
    // nlohmann's parser and its copies recurse: a line of 50,000 `[` must not take the stack; and a
    // key given twice is refused, not silently the last one.
    auto parsed = detail::parse_strict<Json>(line, service.options.max_nesting);
    if (auto* why = std::get_if<detail::StrictJsonError>(&parsed)) {
        using Kind = detail::StrictJsonError::Kind;
        return refuse(why->kind == Kind::syntax ? RpcError::parse_error : RpcError::invalid_request, why->message,
                      why->kind == Kind::duplicate_key ? readable_id(line, why->message) : Json(nullptr));
    }
    const Json j = std::move(std::get<Json>(parsed));
    if (!j.is_array()) {
        auto one = answer_one(service, *deciders_, j, client_);
        return one ? dump(*one) : "";
    }
    if (j.empty()) return refuse(RpcError::invalid_request, "an empty batch: expected at least one request");
    Json answers = Json::array();
    for (const Json& request : j)
        if (auto one = answer_one(service, *deciders_, request, client_)) answers.push_back(std::move(*one));
    return answers.empty() ? "" : dump(answers);
}

}  // namespace ethos
