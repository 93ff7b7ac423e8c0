// Fuzz target (differential): integer arithmetic through a generated policy. From the bytes a
// FuzzedDataProvider builds the blackboard first (int inputs a, b, c and a number x: edge values,
// small values, anything) and then a small governor whose `const`s and whose traced definition
// `probe: int` compute integer expressions over `+ - * %`, unary `-`, `abs`, `min`, `max`, and
// `floor`/`ceil` of numbers (x, number literals, the true division `int / int`), from int
// literals (the smallest int written as `-9223372036854775807 - 1`), the consts and the inputs.
// Alongside, the target computes the expected value with __builtin_*_overflow and the language's
// documented semantics (docs/language.md): `%` is Python's, with the sign of the divisor, `x % -1`
// is 0 and `x % 0` a fault; `/` is true division into a number; floor/ceil fault unless the
// result fits in an int. The policy is loaded from text (ethos::Policy, its case file in the
// scratch folder) and decided with one candidate; `probe` is read from the decision's JSON (the
// governor's `trace:`). The property:
//   - a const whose value overflows (or faults), used or not, is an error of the program (E0389):
//     the load fails, saying the constant cannot be computed; every other generated policy loads;
//   - the decision's `probe` is exactly the expected int, with no fault; or, when the expected
//     computation overflowed (or divided by zero), `probe` is none and the candidate's fault is
//     positioned (`… (at arith.policy:L:C)`) — never a wrong number, never a signal.
// floor/ceil of a double in [9.2e18, 2^63) fits an int, which the evaluator refused before 6d2ba16
// (`|x| < 9.2e18`): there either outcome passes, as long as a value given is exact.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "common.hpp"
#include "ethos/json.hpp"

namespace {

using namespace ethos;

constexpr std::int64_t min_int = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t max_int = std::numeric_limits<std::int64_t>::max();

// What an expression is expected to give: an int (or a number), a fault, or — only in the gap
// above 9.2e18 — either the exact value or a fault.
struct Ref {
    enum State { value, fault, either } state = value;
    std::int64_t i = 0;
    double x = 0;
};

Ref::State join(Ref::State a, Ref::State b) {
    if (a == Ref::fault || b == Ref::fault) return Ref::fault;
    return a == Ref::either || b == Ref::either ? Ref::either : Ref::value;
}

struct Expr {
    std::string text;
    Ref ref;
    bool constant = true;   // no input in it
};

std::string int_literal(std::int64_t v) {
    if (v == min_int) return "(-9223372036854775807 - 1)";
    if (v < 0) return "(-" + std::to_string(-v) + ")";
    return std::to_string(v);
}

std::string number_literal(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", std::fabs(v));
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return std::signbit(v) ? "(-" + s + ")" : s;
}

class Generator {
public:
    Generator(FuzzedDataProvider& in, std::int64_t a, std::int64_t b, std::int64_t c, double x)
        : in_(in), inputs_{a, b, c}, x_(x) {}

    // The consts declared so far: their names' values.
    std::vector<Ref> consts;

    std::int64_t literal() {
        switch (in_.ConsumeIntegralInRange(0, 4)) {
            case 0: return in_.ConsumeIntegralInRange<std::int64_t>(-3, 12);
            case 1: return max_int - in_.ConsumeIntegralInRange<std::int64_t>(0, 2);
            case 2: return min_int + in_.ConsumeIntegralInRange<std::int64_t>(0, 2);
            case 3: return (std::int64_t{1} << in_.ConsumeIntegralInRange(0, 62)) * (in_.ConsumeBool() ? 1 : -1);
            default: return in_.ConsumeIntegral<std::int64_t>();
        }
    }

    Expr integer(int depth, bool inputs) {
        const int pick = depth <= 0 || in_.remaining_bytes() == 0 ? in_.ConsumeIntegralInRange(0, 2) : in_.ConsumeIntegralInRange(0, 12);
        switch (pick) {
            case 0: {
                const std::int64_t v = literal();
                return {int_literal(v), {Ref::value, v, 0}, true};
            }
            case 1:
                if (inputs) {
                    const int i = in_.ConsumeIntegralInRange(0, 2);
                    return {std::string(1, static_cast<char>('a' + i)), {Ref::value, inputs_[i], 0}, false};
                }
                [[fallthrough]];
            case 2:
                if (!consts.empty()) {
                    const std::size_t k = in_.ConsumeIntegralInRange<std::size_t>(0, consts.size() - 1);
                    return {"k" + std::to_string(k), consts[k], true};
                }
                return {"0", {Ref::value, 0, 0}, true};
            case 3: case 4: case 5: case 6: {
                static constexpr const char* ops[] = {" + ", " - ", " * ", " % "};
                const int op = pick - 3;
                Expr l = integer(depth - 1, inputs), r = integer(depth - 1, inputs);
                Expr e{"(" + l.text + ops[op] + r.text + ")", {join(l.ref.state, r.ref.state), 0, 0}, l.constant && r.constant};
                if (e.ref.state == Ref::fault) return e;
                const std::int64_t p = l.ref.i, q = r.ref.i;
                bool bad = false;
                switch (op) {
                    case 0: bad = __builtin_add_overflow(p, q, &e.ref.i); break;
                    case 1: bad = __builtin_sub_overflow(p, q, &e.ref.i); break;
                    case 2: bad = __builtin_mul_overflow(p, q, &e.ref.i); break;
                    default:
                        if (q == 0) bad = true;
                        else if (q == -1) e.ref.i = 0;
                        else {
                            std::int64_t m = p % q;
                            if (m != 0 && ((m < 0) != (q < 0))) m += q;   // the sign of the divisor
                            e.ref.i = m;
                        }
                }
                if (bad) e.ref.state = Ref::fault;
                return e;
            }
            case 7: {
                Expr v = integer(depth - 1, inputs);
                Expr e{"(-" + v.text + ")", v.ref, v.constant};
                if (e.ref.state == Ref::fault) return e;
                if (v.ref.i == min_int) e.ref.state = Ref::fault;
                else e.ref.i = -v.ref.i;
                return e;
            }
            case 8: {
                Expr v = integer(depth - 1, inputs);
                Expr e{"abs(" + v.text + ")", v.ref, v.constant};
                if (e.ref.state == Ref::fault) return e;
                if (v.ref.i == min_int) e.ref.state = Ref::fault;
                else e.ref.i = v.ref.i < 0 ? -v.ref.i : v.ref.i;
                return e;
            }
            case 9: case 10: {
                const bool is_min = pick == 9;
                Expr l = integer(depth - 1, inputs), r = integer(depth - 1, inputs);
                Expr e{std::string(is_min ? "min(" : "max(") + l.text + ", " + r.text + ")", {join(l.ref.state, r.ref.state), 0, 0},
                       l.constant && r.constant};
                // Exact: the ints compared as ints (an int pair that rounds to one double beyond 2^53
                // once gave the first of the two, fixed in 50f2556).
                e.ref.i = is_min ? std::min(l.ref.i, r.ref.i) : std::max(l.ref.i, r.ref.i);
                return e;
            }
            default: {
                const bool is_floor = pick == 11;
                Expr n = number(depth - 1, inputs);
                Expr e{std::string(is_floor ? "floor(" : "ceil(") + n.text + ")", n.ref, n.constant};
                if (e.ref.state == Ref::fault) return e;
                const double r = is_floor ? std::floor(n.ref.x) : std::ceil(n.ref.x);
                if (r >= -9.2e18 && r <= 9.2e18 && std::fabs(r) < 9.2e18) {
                    e.ref.i = static_cast<std::int64_t>(r);
                } else if (r >= -9223372036854775808.0 && r < 9223372036854775808.0) {
                    e.ref.i = static_cast<std::int64_t>(r);   // fits, but beyond the evaluator's bound
                    e.ref.state = Ref::either;
                } else {
                    e.ref.state = Ref::fault;
                }
                return e;
            }
        }
    }

    Expr number(int depth, bool inputs) {
        const int pick = depth <= 0 ? in_.ConsumeIntegralInRange(0, 1) : in_.ConsumeIntegralInRange(0, 3);
        if (pick == 0 && inputs) return {"x", {Ref::value, 0, x_}, false};
        if (pick <= 1) {
            double v = fuzz_double();
            return {number_literal(v), {Ref::value, 0, v}, true};
        }
        Expr l = integer(depth - 1, inputs), r = integer(depth - 1, inputs);
        Expr e{"(" + l.text + " / " + r.text + ")", {join(l.ref.state, r.ref.state), 0, 0}, l.constant && r.constant};
        if (e.ref.state == Ref::fault) return e;
        if (r.ref.i == 0) e.ref.state = Ref::fault;
        else e.ref.x = static_cast<double>(l.ref.i) / static_cast<double>(r.ref.i);
        return e;
    }

    double fuzz_double() {
        static constexpr double edges[] = {0.5, -0.5, 1.5, -2.5, 9.2e18, -9.2e18, 9.2233720368547748e18, 9.2233720368547758e18,
                                           -9.2233720368547758e18, -9.2233720368547779e18, 1e19, 4503599627370495.5, 1e300};
        if (in_.ConsumeBool()) return edges[in_.ConsumeIntegralInRange<std::size_t>(0, std::size(edges) - 1)];
        double v = in_.ConsumeFloatingPoint<double>();
        if (v != 0 && std::fabs(v) < 1e-300) v = 0;   // no subnormal literals
        return v;
    }

private:
    FuzzedDataProvider& in_;
    std::int64_t inputs_[3];
    double x_;
};

std::int64_t fuzz_int(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange(0, 3)) {
        case 0: return in.ConsumeIntegralInRange<std::int64_t>(-5, 40);
        case 1: return max_int - in.ConsumeIntegralInRange<std::int64_t>(0, 2);
        case 2: return min_int + in.ConsumeIntegralInRange<std::int64_t>(0, 2);
        default: return in.ConsumeIntegral<std::int64_t>();
    }
}

// The inputs the generated expressions read; the rest of the policy is fuzz::one_behaviour_governor.
constexpr const char* head = R"(import std.psrb;

input a: int;
input b: int;
input c: int;
input x: number;
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& dir = fuzz::one_behaviour_folder("arith", "arith.csv");
    FuzzedDataProvider in(data, size);
    const std::int64_t a = fuzz_int(in), b = fuzz_int(in), c = fuzz_int(in);
    double x = in.ConsumeBool() ? static_cast<double>(fuzz_int(in)) + (in.ConsumeBool() ? 0.5 : 0.0) : in.ConsumeFloatingPoint<double>();
    Generator gen(in, a, b, c, x);
    std::string text = head;
    bool const_fault = false, const_either = false;
    const int consts = in.ConsumeIntegralInRange(0, 3);
    for (int k = 0; k < consts; ++k) {
        Expr e = gen.integer(in.ConsumeIntegralInRange(0, 4), /*inputs=*/false);
        text += "const k" + std::to_string(k) + ": int = " + e.text + ";\n";
        const_fault = const_fault || e.ref.state == Ref::fault;
        const_either = const_either || e.ref.state == Ref::either;
        gen.consts.push_back(e.ref);
    }
    const Expr probe = gen.integer(in.ConsumeIntegralInRange(0, 5), /*inputs=*/true);
    text += "def probe: int = " + probe.text + ";\n";
    // The consts are traced in one input of two, so that both used and unused ones are checked
    // (an unused const that faults is an error too, E0389).
    const bool traced = consts > 0 && in.ConsumeBool();
    if (traced) {
        text += "def consts: list<int> = [";
        for (int k = 0; k < consts; ++k) text += (k ? ", k" : "k") + std::to_string(k);
        text += "];\n";
    }
    text += fuzz::one_behaviour_governor("arith", "arith.csv");
    text += traced ? "    trace: [probe, consts];\n}\n" : "    trace: [probe];\n}\n";

    const std::string name = (dir / "arith.policy").string();
    Loaded<Policy> policy = Policy::load(std::vector<Source>{{name, text}});
    if (const_fault) {
        if (policy) fuzz::finding("a const that overflows (or faults) loaded", text);
        if (policy.text().find("cannot be computed") == std::string::npos)
            fuzz::finding("a const that overflows failed to load for another reason", text + "\n" + policy.text());
        return 0;
    }
    if (!policy) {
        if (const_either && policy.text().find("cannot be computed") != std::string::npos) return 0;
        fuzz::finding("a generated policy does not load", text + "\n" + policy.text());
    }
    const Policy& p = *policy.value;
    Blackboard bb(p);
    const char* names[] = {"a", "b", "c"};
    const std::int64_t values[] = {a, b, c};
    for (int i = 0; i < 3; ++i)
        if (Status s = bb.set(p.input(names[i]).value(), values[i]); !s) fuzz::finding("an int input refused", s.error().message);
    if (Status s = bb.set(p.input("x").value(), x); !s) fuzz::finding("a number input refused", s.error().message);
    Decider decider(p);
    const Behaviour act = p.behaviour("act").value();
    if (Status s = decider.decide(bb, std::span<const Behaviour>(&act, 1), p.character("middling").value()); !s)
        fuzz::finding("the decider refused a complete blackboard", s.error().message);
    const Decision& d = decider.decision();
    const nlohmann::ordered_json j = to_json(d);
    const auto& got = j.at("candidates").at(0).at("probe");
    const std::optional<std::string> fault = d.candidate(0).fault();
    const std::string context = text + "\na=" + std::to_string(a) + " b=" + std::to_string(b) + " c=" + std::to_string(c) +
                                " x=" + number_literal(x) + "\nprobe: " + got.dump() + "\nfault: " + fault.value_or("none");
    const bool faulted = got.is_null() && fault && fault->find("(at " + name + ":") != std::string::npos;
    switch (probe.ref.state) {
        case Ref::value:
            if (fault || !got.is_number_integer() || got.get<std::int64_t>() != probe.ref.i)
                fuzz::finding(("the engine's int differs from the reference " + std::to_string(probe.ref.i)).c_str(), context);
            break;
        case Ref::fault:
            if (!faulted) fuzz::finding("an overflow that is not a positioned fault", context);
            break;
        case Ref::either:
            if (!faulted && (fault || !got.is_number_integer() || got.get<std::int64_t>() != probe.ref.i))
                fuzz::finding(("neither a fault nor the exact int " + std::to_string(probe.ref.i)).c_str(), context);
            break;
    }
    return 0;
}
