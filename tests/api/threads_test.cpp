// One const Policy shared by several threads, each with its own Decider: every thread's decisions
// are the single-threaded ones, byte for byte (ethos::to_json), round after round. With the
// facility policy on a fixed set of requests everywhere, and with the reference policy on every
// reference call where the reference's data is.
#include <atomic>
#include <functional>
#include <thread>

#include "support.hpp"

namespace ethos::api_test {
namespace {

// `load` gives a fresh policy each call: its lazily built parts (if any) are first touched by the
// threads, not by an earlier test or by the single-threaded run.
void same_in_threads(const std::function<Policy()>& load, const std::vector<json>& calls) {
    const Policy policy = load();

    // Single-threaded, with a decider that is dropped before the threads start.
    std::vector<std::string> expected;
    {
        const Policy other = load();
        Decider d(other);
        for (const json& call : calls) {
            Request r = must(read_request(other, call));
            must_ok(d.decide(r.blackboard, r.candidates, r.character));
            expected.push_back(to_json(d.decision()).dump());
        }
    }
    REQUIRE(expected.size() == calls.size());
    REQUIRE(!calls.empty());

    constexpr int threads = 4, rounds = 3;
    std::vector<std::vector<std::string>> got(threads);
    std::vector<std::string> failures(threads);
    std::atomic<int> ready{0};
    {
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t) {
            pool.emplace_back([&, t] {
                Decider d(policy);   // each thread its own decider on the one shared policy
                // Each thread reads its own requests (read_request is a const use of the policy too).
                std::vector<Request> requests;
                for (const json& call : calls) {
                    auto r = read_request(policy, call);
                    if (!r) {
                        failures[t] = r.error().message;
                        return;
                    }
                    requests.push_back(std::move(r).value());
                }
                ready.fetch_add(1);
                while (ready.load() < threads) std::this_thread::yield();   // decide at the same time
                for (int round = 0; round < rounds; ++round) {
                    // Threads walk the calls from different places, so different calls overlap.
                    for (std::size_t k = 0; k < requests.size(); ++k) {
                        const std::size_t i = (k + static_cast<std::size_t>(t) * 37) % requests.size();
                        const Request& r = requests[i];
                        if (Status s = d.decide(r.blackboard, r.candidates, r.character); !s) {
                            failures[t] = s.error().message;
                            return;
                        }
                        std::string dump = to_json(d.decision()).dump();
                        if (dump != expected[i]) {
                            failures[t] = "round " + std::to_string(round) + ", call " + std::to_string(i) + " differs:\n" + dump +
                                          "\nexpected:\n" + expected[i];
                            return;
                        }
                        got[t].push_back(std::move(dump));
                    }
                }
            });
        }
        for (std::thread& th : pool) th.join();
    }
    for (int t = 0; t < threads; ++t) {
        INFO("thread ", t);
        CHECK_MESSAGE(failures[t].empty(), failures[t]);
        CHECK(got[t].size() == calls.size() * rounds);
    }
}

}  // namespace

TEST_CASE("api: four threads sharing one const facility Policy decide 24 requests as one thread does") {
    const json requests = json::parse(read_text(source_dir() / "tests" / "api" / "facility_requests.json"));
    same_in_threads(load_facility_policy, std::vector<json>(requests.begin(), requests.end()));
}

TEST_CASE("api: four threads sharing one const Policy decide every reference call as one thread does") {
    if (!need_medication_reference()) return;
    std::vector<json> requests;
    for (const Call& call : reference_calls()) requests.push_back(call.request);
    same_in_threads(load_reference_policy, requests);
}

}  // namespace ethos::api_test
