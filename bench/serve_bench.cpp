// What `ethos serve` buys over one `ethos decide` process per decision: decisions per second and
// p50/p99 latency through the real server (a separate `ethos serve` process on a Unix socket, with
// 1, 4 and 16 clients, each its own connection sending one request at a time, and 1 client over
// loopback TCP), against spawning `ethos decide POLICY --input FILE --format json` for every
// decision, sequentially; the ratios come out of the same run.
//
// The requests are every governor call of the paper's 24 runs (the cases and characters of
// scenarios/table1.scenario, with policies/facility.policy), made at start-up by `ethos run
// --format json` and turned into decide requests as tests/schema/validate.py's as_request does
// (records, which the trace writes as lists in field order, become objects by the schema's $defs).
// Every answer is checked to be a result with its request's id (the timed loops look at the
// answer's head only, so that the clients do not parse kilobytes on a core the server needs); the
// warm-up parses every answer, every decide process's output must equal serve's decision, the
// server's `stats` must count every decision sent, and the server must exit 0 on SIGTERM; any
// failure stops the bench (and kills the server). Beside each serve row: the CPU time per decision
// of the server (from /proc, so Linux only) and of the bench's own client threads, which share
// the machine's cores with it.
//
//   build/bench/serve_bench [seconds per serve configuration, default 2] [decide processes, default 50] [ethos binary]
//
// (run from anywhere; the ethos binary defaults to the build's own, the commands run in the source dir)
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>   // before Boost.Asio 1.74, whose awaitable.hpp uses std::exchange unincluded
#include <vector>

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace asio = boost::asio;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using ojson = nlohmann::ordered_json;   // field order matters: records are lists in field order

constexpr const char* policy = "policies/facility.policy";
pid_t server_pid = -1;
fs::path temp_dir;   // the socket and the decide requests

[[noreturn]] void fatal(const std::string& what) {
    std::fprintf(stderr, "serve_bench: FAILED: %s\n", what.c_str());
    std::fflush(stdout);   // not fflush(nullptr): that would wait for the log reader's FILE lock
    std::fflush(stderr);
    if (server_pid > 0 && ::kill(server_pid, SIGKILL) == 0) ::waitpid(server_pid, nullptr, 0);   // our own child, by its id
    std::error_code ignored;
    if (!temp_dir.empty()) fs::remove_all(temp_dir, ignored);
    std::_Exit(1);
}

std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs ethos with these arguments (cwd: the source dir, which is the bench's own) and gives stdout.
std::string ethos_output(const std::string& ethos, const std::vector<std::string>& args) {
    std::string command = quoted(ethos);
    for (const std::string& a : args) {
        command += ' ';   // not `" " + quoted(a)`: g++ 12 at -O3 warns falsely on it (-Wrestrict)
        command += quoted(a);
    }
    FILE* p = ::popen(command.c_str(), "r");
    if (!p) fatal("cannot run " + command);
    std::string out;
    char chunk[65536];
    for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, p)) > 0;) out.append(chunk, n);
    const int status = ::pclose(p);
    if (status != 0) fatal(command + " exited with status " + std::to_string(status));
    return out;
}

// as_request's `value`: a record written as a list becomes an object by its $def's field order.
ojson value(const ojson& v, const ojson& s, const ojson& defs) {
    const ojson options = s.contains("anyOf") ? s["anyOf"] : ojson::array({s});
    for (const ojson& option : options) {
        if (!option.contains("$ref") || !v.is_array()) continue;
        const std::string ref = option["$ref"];
        const ojson& fields = defs.at(ref.substr(ref.rfind('/') + 1)).at("properties");
        ojson record = ojson::object();
        std::size_t i = 0;
        for (auto it = fields.begin(); it != fields.end() && i < v.size(); ++it, ++i) record[it.key()] = value(v[i], it.value(), defs);
        return record;
    }
    return v;
}

struct Request {
    std::string what;     // "case1 a step 2"
    std::string params;   // compact JSON
};

// The names in `key: [x, y, z];` of the table file. (By hand: std::regex trips g++ 12's false
// -Wmaybe-uninitialized at -O3 under the sanitizers, which CI builds with warnings as errors.)
std::vector<std::string> listed(const std::string& text, const std::string& key) {
    auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    auto skip_space = [&](std::size_t i) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        return i;
    };
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
        if ((at > 0 && ident(text[at - 1])) || (at + key.size() < text.size() && ident(text[at + key.size()]))) continue;
        std::size_t i = skip_space(at + key.size());
        if (i >= text.size() || text[i] != ':') continue;
        i = skip_space(i + 1);
        if (i >= text.size() || text[i] != '[') continue;
        const std::size_t close = text.find(']', i);
        if (close == std::string::npos) break;
        std::vector<std::string> out;
        std::string name;
        for (std::size_t k = i + 1; k <= close; ++k) {
            if (k < close && ident(text[k])) {
                name += text[k];
            } else if (!name.empty()) {
                out.push_back(name);
                name.clear();
            }
        }
        return out;
    }
    fatal("table1.scenario has no `" + key + ": [...]`");
}

std::vector<Request> table_requests(const std::string& ethos, std::size_t& runs) {
    std::ifstream in("scenarios/table1.scenario");
    std::stringstream text;
    text << in.rdbuf();
    const std::vector<std::string> cases = listed(text.str(), "scenarios"), characters = listed(text.str(), "characters");
    const ojson schema = ojson::parse(ethos_output(ethos, {"schema", policy}));
    const ojson defs = schema.value("$defs", ojson::object());
    const ojson& inputs = schema.at("properties").at("blackboard").at("properties");
    std::vector<Request> requests;
    runs = 0;
    for (const std::string& c : cases) {
        const std::string file = "scenarios/" + c + ".scenario";
        if (!fs::exists(file)) fatal(file + " (a scenario of table1) does not exist");
        for (const std::string& character : characters) {
            ++runs;
            const ojson trace = ojson::parse(ethos_output(ethos, {"run", file, "--policy", policy, "--character", character, "--format", "json"}));
            for (const ojson& d : trace.at("decisions")) {
                ojson request = {{"character", character}, {"candidates", ojson::array()}, {"blackboard", ojson::object()}};
                for (const ojson& candidate : d.at("candidates")) request["candidates"].push_back(candidate.at("action"));
                for (const auto& [name, v] : d.at("blackboard").items()) request["blackboard"][name] = value(v, inputs.at(name), defs);
                requests.push_back({c + " " + character + " step " + std::to_string(d.value("step", 0)), request.dump()});
            }
        }
    }
    if (requests.empty()) fatal("the 24 runs made no governor call");
    return requests;
}

std::string line_of(const Request& r, long long id) {
    return R"({"jsonrpc":"2.0","id":)" + std::to_string(id) + R"(,"method":"decide","params":)" + r.params + "}\n";
}

// The server's stderr, line by line, as it comes.
struct Log {
    std::mutex m;
    std::condition_variable cv;
    std::vector<std::string> lines;
    bool closed = false;
    std::string all() {
        std::lock_guard lock(m);
        std::string out;
        for (const std::string& l : lines) out += "  " + l + "\n";
        return out;
    }
    // The first line that starts with `head` (waits up to 30 s for it).
    std::optional<std::string> wait_for(const std::string& head) {
        std::unique_lock lock(m);
        std::optional<std::string> found;
        cv.wait_for(lock, std::chrono::seconds(30), [&] {
            for (const std::string& l : lines)
                if (l.rfind(head, 0) == 0) return found = l, true;
            return closed;
        });
        return found;
    }
};

void spawn_actions(posix_spawn_file_actions_t& fa, int out_fd, int out_target, const char* err_file) {
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    if (out_fd >= 0) posix_spawn_file_actions_adddup2(&fa, out_fd, out_target);
    if (err_file) posix_spawn_file_actions_addopen(&fa, 2, err_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
}

pid_t spawn(const std::vector<std::string>& argv, posix_spawn_file_actions_t& fa) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    if (const int e = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ); e != 0)
        fatal("cannot spawn " + argv[0] + ": " + std::strerror(e));
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

// The answer is a result for this id. The head check is exact for the server's own member order
// ({"jsonrpc","id","result"}); any other line is parsed in full before it is called wrong.
void check_answer(const std::string& answer, long long id, const Request& r) {
    const std::string head = R"({"jsonrpc":"2.0","id":)" + std::to_string(id) + R"(,"result":{)";
    if (answer.compare(0, head.size(), head) == 0 && answer.back() == '}') return;
    const nlohmann::json j = nlohmann::json::parse(answer, nullptr, false);
    if (!j.is_discarded() && j.value("jsonrpc", "") == "2.0" && j.contains("id") && j["id"] == id && j.contains("result") &&
        !j.contains("error"))
        return;
    fatal("request " + std::to_string(id) + " (" + r.what + ") was answered with\n  " + answer.substr(0, 600));
}

template <typename Socket>
struct Client {
    Socket socket;
    std::string buffer;
    explicit Client(asio::io_context& io) : socket(io) {}
    std::string ask(const std::string& line) {
        boost::system::error_code ec;
        asio::write(socket, asio::buffer(line), ec);
        if (ec) fatal("writing a request: " + ec.message());
        const std::size_t n = asio::read_until(socket, asio::dynamic_buffer(buffer), '\n', ec);
        if (ec) fatal("reading an answer: " + ec.message());
        std::string answer = buffer.substr(0, n - 1);
        buffer.erase(0, n);
        return answer;
    }
};
using UnixClient = Client<asio::local::stream_protocol::socket>;
using TcpClient = Client<asio::ip::tcp::socket>;

// CPU seconds (user + system) the server has used so far, from /proc (Linux), and the bench's own.
double server_cpu() {
    std::ifstream in("/proc/" + std::to_string(server_pid) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream fields(stat.substr(stat.rfind(')') + 2));   // after the command's name: field 3 on
    std::string field;
    double ticks = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i)
        if (i >= 14) ticks += std::stod(field);                    // utime, stime
    return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}
double own_cpu() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

struct Measured {
    std::string what;
    std::size_t count = 0;
    double seconds = 0, p50_us = 0, p99_us = 0;
    double server_cpu_us = -1, client_cpu_us = -1;   // per decision
    double rate() const { return static_cast<double>(count) / seconds; }
};

double percentile(std::vector<double>& v, double p) {   // nearest rank
    std::sort(v.begin(), v.end());
    const std::size_t rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

// C clients, each on its own connection, each sending the requests one at a time (client i starts
// at i/C of the way through the set) until `seconds` have passed.
template <typename Make>
Measured run_clients(const std::string& what, std::size_t clients, double seconds, const std::vector<Request>& requests,
                     long long& next_id, Make make) {
    asio::io_context io;
    std::vector<std::unique_ptr<typename std::invoke_result_t<Make, asio::io_context&>::element_type>> conns;
    for (std::size_t i = 0; i < clients; ++i) conns.push_back(make(io));
    std::vector<std::vector<double>> latencies(clients);
    std::barrier start(static_cast<std::ptrdiff_t>(clients) + 1);
    Clock::time_point begin, deadline;
    std::vector<std::thread> threads;
    const long long base = next_id;
    for (std::size_t i = 0; i < clients; ++i) {
        threads.emplace_back([&, i] {
            auto& client = *conns[i];
            auto& mine = latencies[i];
            mine.reserve(1 << 16);
            std::size_t k = i * requests.size() / clients;
            long long id = base + static_cast<long long>(i) * 1'000'000'000LL;
            start.arrive_and_wait();
            while (Clock::now() < deadline) {
                const Request& r = requests[k++ % requests.size()];
                const std::string line = line_of(r, ++id);
                const auto t0 = Clock::now();
                const std::string answer = client.ask(line);
                mine.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
                check_answer(answer, id, r);
            }
        });
    }
    const double server0 = server_cpu(), own0 = own_cpu();
    begin = Clock::now();
    deadline = begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    start.arrive_and_wait();
    for (std::thread& t : threads) t.join();
    const double wall = std::chrono::duration<double>(Clock::now() - begin).count();
    const double server_used = server_cpu() - server0, own_used = own_cpu() - own0;
    next_id = base + static_cast<long long>(clients) * 1'000'000'000LL;
    std::vector<double> all;
    for (const auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
    if (all.empty()) fatal(what + ": no request was answered");
    Measured m{what, all.size(), wall, 0, 0};
    m.p50_us = percentile(all, 0.50);
    m.p99_us = percentile(all, 0.99);
    m.server_cpu_us = server_used * 1e6 / static_cast<double>(m.count);
    m.client_cpu_us = own_used * 1e6 / static_cast<double>(m.count);
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    const double seconds = argc > 1 ? std::max(0.1, std::atof(argv[1])) : 2.0;
    const std::size_t decide_runs = argc > 2 ? static_cast<std::size_t>(std::max(1, std::atoi(argv[2]))) : 50;
    const std::string ethos = fs::absolute(argc > 3 ? argv[3] : ETHOS_BINARY).string();
    if (!fs::exists(ethos)) fatal(ethos + " does not exist");
    if (::chdir(ETHOS_SOURCE_DIR) != 0) fatal(std::string("cannot enter ") + ETHOS_SOURCE_DIR);
    ::signal(SIGPIPE, SIG_IGN);

    std::size_t runs = 0;
    const auto made = Clock::now();
    const std::vector<Request> requests = table_requests(ethos, runs);
    std::printf("serve_bench: %zu requests (every governor call of %zu runs of table1, %s), made in %.1f s\n", requests.size(), runs,
                policy, std::chrono::duration<double>(Clock::now() - made).count());
    std::printf("  %u cores; %.1f s per serve configuration; %zu decide processes\n", std::thread::hardware_concurrency(), seconds,
                decide_runs);

    char dir_template[] = "/tmp/serve_bench.XXXXXX";
    if (!::mkdtemp(dir_template)) fatal("cannot make a temporary directory");
    const fs::path dir = temp_dir = dir_template;
    const std::string socket_path = (dir / "ethos.sock").string();

    // The server: its stderr comes to us through a pipe, read by a thread.
    int err_pipe[2];
    if (::pipe2(err_pipe, O_CLOEXEC) != 0) fatal("pipe");
    posix_spawn_file_actions_t fa;
    spawn_actions(fa, err_pipe[1], 2, nullptr);
    server_pid = spawn({ethos, "serve", policy, "--socket", socket_path, "--tcp", "0"}, fa);
    ::close(err_pipe[1]);
    Log log;
    std::thread log_reader([&] {
        FILE* f = ::fdopen(err_pipe[0], "r");
        char buf[8192];
        while (std::fgets(buf, sizeof buf, f)) {
            std::string l = buf;
            if (!l.empty() && l.back() == '\n') l.pop_back();
            if (const auto at = l.find(" ethos serve: "); at != std::string::npos) l.erase(0, at + 14);   // after its time (docs/serve.md §7)
            std::lock_guard lock(log.m);
            log.lines.push_back(l);
            log.cv.notify_all();
        }
        std::fclose(f);
        std::lock_guard lock(log.m);
        log.closed = true;
        log.cv.notify_all();
    });
    const std::optional<std::string> serving = log.wait_for("serving ");
    const std::optional<std::string> tcp = log.wait_for("listening on tcp:127.0.0.1:");
    if (!serving || !tcp || !log.wait_for("ready")) fatal("the server did not get ready; its stderr:\n" + log.all());
    const auto port = static_cast<unsigned short>(std::stoi(tcp->substr(tcp->rfind(':') + 1)));
    std::printf("  server pid %d: %s; unix:%s, tcp:127.0.0.1:%u\n", server_pid, serving->c_str(), socket_path.c_str(), port);
    std::fflush(stdout);

    asio::io_context io;
    auto unix_client = [&](asio::io_context& ctx) {
        auto c = std::make_unique<UnixClient>(ctx);
        for (int attempt = 0;; ++attempt) {   // ready is logged after the bind; still, wait for the socket to accept
            boost::system::error_code ec;
            c->socket.connect(asio::local::stream_protocol::endpoint(socket_path), ec);
            if (!ec) return c;
            if (attempt == 300) fatal("cannot connect to " + socket_path + ": " + ec.message());
            c->socket.close();
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    };
    auto tcp_client = [&](asio::io_context& ctx) {
        auto c = std::make_unique<TcpClient>(ctx);
        boost::system::error_code ec;
        c->socket.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), ec);
        if (ec) fatal("cannot connect to tcp port " + std::to_string(port) + ": " + ec.message());
        c->socket.set_option(asio::ip::tcp::no_delay(true));
        return c;
    };

    // Warm-up: every request twice on one connection, the answers parsed in full; the decisions are
    // kept to compare with the decide processes'.
    long long next_id = 0;
    std::size_t decided = 0;
    std::vector<nlohmann::json> decisions(requests.size());
    {
        auto c = unix_client(io);
        for (int round = 0; round < 2; ++round)
            for (std::size_t i = 0; i < requests.size(); ++i) {
                const long long id = ++next_id;
                const std::string answer = c->ask(line_of(requests[i], id));
                const nlohmann::json j = nlohmann::json::parse(answer, nullptr, false);
                if (j.is_discarded() || j.value("id", -1LL) != id || !j.contains("result") || !j["result"].contains("decision"))
                    fatal("warm-up: " + requests[i].what + " was answered with\n  " + answer.substr(0, 600));
                decisions[i] = j["result"]["decision"];
                ++decided;
            }
    }

    std::vector<Measured> serve;
    for (std::size_t clients : {1, 4, 16}) {
        serve.push_back(run_clients("serve, unix socket, " + std::to_string(clients) + (clients == 1 ? " client" : " clients"), clients,
                                    seconds, requests, next_id, unix_client));
        decided += serve.back().count;
    }
    const Measured over_tcp = run_clients("serve, tcp, 1 client", 1, seconds, requests, next_id, tcp_client);
    decided += over_tcp.count;

    // The server's own count: every decide it was sent (the warm-up and the timed ones).
    {
        auto c = unix_client(io);
        const nlohmann::json j = nlohmann::json::parse(c->ask(R"({"jsonrpc":"2.0","id":"stats","method":"stats"})" "\n"), nullptr, false);
        if (j.is_discarded() || !j.contains("result")) fatal("stats was not answered with a result");
        const auto counted = j["result"].value("decisions", 0ULL);
        if (counted != decided) fatal("stats counts " + std::to_string(counted) + " decisions; the bench sent " + std::to_string(decided));
    }

    // The baseline: one `ethos decide` process per decision, one after the other, spread over the set.
    std::vector<double> spawn_latencies;
    const auto baseline_begin = Clock::now();
    const std::string err_file = (dir / "decide.err").string();
    for (std::size_t k = 0; k < decide_runs; ++k) {
        const std::size_t i = (k * 7919) % requests.size();   // a prime stride: every case and character
        const std::string input = (dir / ("request" + std::to_string(i) + ".json")).string();
        if (!fs::exists(input)) std::ofstream(input) << requests[i].params;
        const auto t0 = Clock::now();
        int out[2];
        if (::pipe2(out, O_CLOEXEC) != 0) fatal("pipe");
        posix_spawn_file_actions_t dfa;
        spawn_actions(dfa, out[1], 1, err_file.c_str());
        const pid_t pid = spawn({ethos, "decide", policy, "--input", input, "--format", "json"}, dfa);
        ::close(out[1]);
        std::string output;
        char chunk[65536];
        for (ssize_t n; (n = ::read(out[0], chunk, sizeof chunk)) > 0;) output.append(chunk, static_cast<std::size_t>(n));
        ::close(out[0]);
        int status = 0;
        ::waitpid(pid, &status, 0);
        spawn_latencies.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::ifstream e(err_file);
            std::stringstream s;
            s << e.rdbuf();
            fatal("ethos decide on " + requests[i].what + " failed:\n" + s.str());
        }
        const nlohmann::json decision = nlohmann::json::parse(output, nullptr, false);
        if (decision != decisions[i]) fatal("ethos decide and serve disagree on " + requests[i].what);
    }
    Measured spawned{"ethos decide, one process each", spawn_latencies.size(),
                     std::chrono::duration<double>(Clock::now() - baseline_begin).count(), 0, 0};
    spawned.p50_us = percentile(spawn_latencies, 0.50);
    spawned.p99_us = percentile(spawn_latencies, 0.99);

    // The end: SIGTERM, a drain, exit 0.
    ::kill(server_pid, SIGTERM);
    int status = 0;
    ::waitpid(server_pid, &status, 0);
    const pid_t stopped = server_pid;
    server_pid = -1;
    log_reader.join();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !log.wait_for("stopped"))
        fatal("the server (pid " + std::to_string(stopped) + ") did not stop cleanly on SIGTERM (status " + std::to_string(status) +
              "); its stderr:\n" + log.all());
    std::error_code ec;
    fs::remove_all(dir, ec);

    std::printf("\n  %-32s %12s %10s %10s %10s %14s\n", "", "decisions/s", "p50 us", "p99 us", "requests", "cpu us/decision");
    auto row = [](const Measured& m) {
        std::printf("  %-32s %12.1f %10.1f %10.1f %10zu", m.what.c_str(), m.rate(), m.p50_us, m.p99_us, m.count);
        if (m.server_cpu_us >= 0) std::printf("   server %.0f, clients %.0f", m.server_cpu_us, m.client_cpu_us);
        std::printf("\n");
    };
    row(spawned);
    for (const Measured& m : serve) row(m);
    row(over_tcp);
    std::printf("\n  %-32s %12s %22s\n", "against one process per decision", "throughput x", "decide p50 / serve p50");
    for (const Measured& m : serve) std::printf("  %-32s %12.1f %22.1f\n", m.what.c_str(), m.rate() / spawned.rate(), spawned.p50_us / m.p50_us);
    std::printf("  %-32s %12.1f %22.1f\n", over_tcp.what.c_str(), over_tcp.rate() / spawned.rate(), spawned.p50_us / over_tcp.p50_us);
    std::printf("\n  every answer a result with its id; %zu decisions counted by the server's stats; the server exited 0 on SIGTERM\n",
                decided);
    return 0;
}
