// Fuzz target: a served policy's lifecycle, through ethos::Service (ethos/service.hpp) as
// `ethos serve` drives it. The service serves a copy of the facility policy in a scratch folder;
// a FuzzedDataProvider reads a program that rewrites that file between reloads (the policy as
// shipped, its governor renamed, cut short at any byte, removed, replaced by a folder or by a
// FIFO with no writer, or arbitrary bytes), asks for reloads (by the protocol's `reload` and by
// Service::reload), and sends decide, ping and stats requests from up to three sessions, opened
// and closed as it goes, naming the governor or another. Properties: every answer is one line, a
// JSON-RPC 2.0 response with exactly one of result and error and a code the protocol lists; a
// reload that fails leaves the served policies exactly as they were (names and digests), and one
// that succeeds serves what it says; a decision answered names a policy served when it was
// asked. A reload that waits on the FIFO is a hang, which libFuzzer's -timeout reports.
#include <fuzzer/FuzzedDataProvider.h>
#include <sys/stat.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "common.hpp"
#include "ethos/service.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ethos;
using nlohmann::json;

struct Files {
    fs::path dir;             // the scratch copy of policies/
    fs::path served;          // the file the service serves: dir/served.policy
    std::string shipped;      // facility.policy's text
};

const Files& files() {
    static const Files f = [] {
        Files out;
        out.dir = fuzz::scratch_dir("lifecycle") / "policies";
        fs::copy(fuzz::source_dir() / "policies", out.dir, fs::copy_options::recursive);
        std::ifstream in(out.dir / "facility.policy", std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        out.shipped = text.str();
        out.served = out.dir / "served.policy";
        return out;
    }();
    return f;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    if (const std::size_t at = text.find(from); at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

void rewrite(FuzzedDataProvider& in) {
    const Files& f = files();
    std::error_code ec;
    fs::remove_all(f.served, ec);
    switch (in.ConsumeIntegralInRange<int>(0, 6)) {
        case 0: fuzz::write_bytes(f.served, f.shipped); break;
        case 1: fuzz::write_bytes(f.served, replaced(f.shipped, "governor facility_governor", "governor renamed_governor")); break;
        case 2: fuzz::write_bytes(f.served, f.shipped.substr(0, in.ConsumeIntegralInRange<std::size_t>(0, f.shipped.size()))); break;
        case 3: break;   // removed
        case 4: fs::create_directory(f.served, ec); break;
        case 5:
            if (::mkfifo(f.served.c_str(), 0600) != 0) fuzz::finding("cannot make a FIFO in the scratch folder");
            break;
        default: fuzz::write_bytes(f.served, in.ConsumeRandomLengthString(256)); break;
    }
}

std::vector<std::pair<std::string, std::string>> served(const Service& s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const ServedPolicy& p : s.policies()) out.emplace_back(p.name, p.digest);
    return out;
}

json check_answer(const std::string& answer, const std::string& line) {
    if (answer.find('\n') != std::string::npos) fuzz::finding("an answer spans several lines", line);
    json r = json::parse(answer, nullptr, /*allow_exceptions=*/false);
    if (r.is_discarded() || !r.is_object() || r.value("jsonrpc", "") != "2.0" || !r.contains("id"))
        fuzz::finding("an answer is not a JSON-RPC 2.0 response", answer);
    if (r.contains("result") == r.contains("error")) fuzz::finding("an answer has not exactly one of result and error", answer);
    if (r.contains("error")) {
        const int code = r["error"].value("code", 0);
        if (code != -32600 && code != -32601 && code != -32602 && code != -32002)
            fuzz::finding("an error answer has a code this program cannot cause (or an internal error)", answer);
    }
    return r;
}

const char* decide_params =
    R"("character": "arw", "candidates": ["record", "snooze"], "blackboard": {"reminder": {"state": "issued", "time": 17,
    "medicine": "med_a", "followups": 4, "snoozes": 2}, "instruction": "SNOOZE", "took_meds": false, "missed": 0,
    "time_since_reminder": 1, "timer_medicine": "med_a", "time_of_day": "day"})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    const Files& f = files();
    std::error_code ec;
    fs::remove_all(f.served, ec);
    fuzz::write_bytes(f.served, f.shipped);
    ServiceOptions options;
    options.policies = {f.served};
    Loaded<Service> started = Service::start(options);
    if (!started) fuzz::finding("the facility policy does not start a service", started.text());
    const Service service = *started.value;
    std::vector<std::unique_ptr<Session>> sessions;
    sessions.push_back(std::make_unique<Session>(service));
    for (int op = 0, id = 1; op < 24 && in.remaining_bytes() > 0; ++op, ++id) {
        const auto before = served(service);
        Session& session = *sessions[in.ConsumeIntegralInRange<std::size_t>(0, sessions.size() - 1)];
        switch (in.ConsumeIntegralInRange<int>(0, 6)) {
            case 0: rewrite(in); break;
            case 1: {
                const std::string line = R"({"jsonrpc": "2.0", "id": )" + std::to_string(id) + R"(, "method": "reload"})";
                const json r = check_answer(session.answer(line), line);
                if (r.contains("error") && served(service) != before) fuzz::finding("a failed reload changed what is served", r.dump());
                break;
            }
            case 2: {
                const Loaded<std::vector<ServedPolicy>> r = service.reload();
                if (!r.ok()) {
                    if (r.problems.empty()) fuzz::finding("a reload failed without a problem");
                    if (served(service) != before) fuzz::finding("a failed reload changed what is served", r.text());
                } else {
                    std::vector<std::pair<std::string, std::string>> said;
                    for (const ServedPolicy& p : *r.value) said.emplace_back(p.name, p.digest);
                    if (said != served(service)) fuzz::finding("a reload serves other than it says");
                }
                break;
            }
            case 3: {
                const std::string policy = in.ConsumeBool() ? "" : (in.ConsumeBool() ? "facility_governor" : "renamed_governor");
                const std::string line = R"({"jsonrpc": "2.0", "id": )" + std::to_string(id) + R"(, "method": "decide", "params": {)" +
                                         (policy.empty() ? "" : R"("policy": ")" + policy + R"(", )") + decide_params + "}}";
                const json r = check_answer(session.answer(line), line);
                if (r.contains("result")) {
                    const std::string name = r["result"].value("policy", "");
                    bool known = false;
                    for (const auto& [n, d] : before) known = known || (n == name && d == r["result"].value("digest", ""));
                    if (!known) fuzz::finding("a decision names a policy that was not served", r.dump());
                }
                break;
            }
            case 4: {
                const std::string line = R"({"jsonrpc": "2.0", "id": )" + std::to_string(id) + (in.ConsumeBool() ? R"(, "method": "ping"})" : R"(, "method": "stats"})");
                check_answer(session.answer(line), line);
                break;
            }
            case 5:
                if (sessions.size() < 3) sessions.push_back(std::make_unique<Session>(service));
                break;
            default:
                if (sessions.size() > 1) sessions.erase(sessions.begin() + static_cast<std::ptrdiff_t>(in.ConsumeIntegralInRange<std::size_t>(0, sessions.size() - 1)));
                break;
        }
    }
    fs::remove_all(f.served, ec);
    return 0;
}
