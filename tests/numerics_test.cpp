// The numerics: decimal rounding (Python's round, numpy's round and the exact-value modes), bin
// edges and the discretisation of continuous distributions, checked against the reference values
// of SPEC §5.2, §5.4 and §6 and against the wellbeing distributions of the reference traces.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/numerics/distribution.hpp"
#include "engine/numerics/rounding.hpp"
#include "tests/support/reference.hpp"

namespace ethos::num {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

constexpr Rounding kModes[] = {Rounding::half_even, Rounding::half_even_scaled, Rounding::half_up, Rounding::half_away,
                               Rounding::toward_zero, Rounding::floor, Rounding::ceil};
constexpr const char* kModeNames[] = {"half_even", "half_even_scaled", "half_up", "half_away",
                                      "toward_zero", "floor", "ceil"};

struct RoundCase {
    double x;
    int digits;
    double expected[7];  // in the order of kModes
};

// Generated with CPython 3.11: round(x, d); numpy 1.24's PyArray_Round (rint(x·p)/p or rint(x/p)·p,
// with numpy's power_of_ten); and decimal.Decimal(x).quantize(…) for the exact-value modes, converted
// back with float(). Where Python's round raises OverflowError the expected value is ±inf.
const RoundCase kRoundCases[] = {
    {-0.42500000000000004, 5, {-0.425, -0.425, -0.425, -0.425, -0.425, -0.42501, -0.425}},
    {-0.42500000000000004, 3, {-0.425, -0.425, -0.425, -0.425, -0.425, -0.426, -0.425}},
    {-0.42500000000000004, 2, {-0.43, -0.43, -0.43, -0.43, -0.42, -0.43, -0.42}},
    {2.675, 2, {2.67, 2.68, 2.67, 2.67, 2.67, 2.67, 2.68}},
    {0.125, 2, {0.12, 0.12, 0.13, 0.13, 0.12, 0.12, 0.13}},
    {0.375, 2, {0.38, 0.38, 0.38, 0.38, 0.37, 0.37, 0.38}},
    {2.5, 0, {2.0, 2.0, 3.0, 3.0, 2.0, 2.0, 3.0}},
    {0.5, 0, {0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0}},
    {1.5, 0, {2.0, 2.0, 2.0, 2.0, 1.0, 1.0, 2.0}},
    {-0.5, 0, {-0.0, -0.0, -0.0, -1.0, -0.0, -1.0, -0.0}},
    {-2.5, 0, {-2.0, -2.0, -2.0, -3.0, -2.0, -3.0, -2.0}},
    {1.005, 2, {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.01}},
    {0.285, 2, {0.28, 0.28, 0.28, 0.28, 0.28, 0.28, 0.29}},
    {1.015, 2, {1.01, 1.01, 1.01, 1.01, 1.01, 1.01, 1.02}},
    {8.345, 2, {8.35, 8.35, 8.35, 8.35, 8.34, 8.34, 8.35}},
    {-0.32499999999999996, 5, {-0.325, -0.325, -0.325, -0.325, -0.32499, -0.325, -0.32499}},
    {-0.32499999999999996, 2, {-0.32, -0.32, -0.32, -0.32, -0.32, -0.33, -0.32}},
    {-0.07500000000000001, 5, {-0.075, -0.075, -0.075, -0.075, -0.075, -0.07501, -0.075}},
    {-0.07500000000000001, 2, {-0.08, -0.08, -0.08, -0.08, -0.07, -0.08, -0.07}},
    {0.025000000000000022, 5, {0.025, 0.025, 0.025, 0.025, 0.025, 0.025, 0.02501}},
    {-0.30000000000000004, 5, {-0.3, -0.3, -0.3, -0.3, -0.3, -0.30001, -0.3}},
    {0.30000000000000004, 15, {0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.300000000000001}},
    {0.30000000000000004, 16, {0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3000000000000001}},
    {0.3333333333333333, 10, {0.3333333333, 0.3333333333, 0.3333333333, 0.3333333333, 0.3333333333, 0.3333333333, 0.3333333334}},
    {3.141592653589793, 4, {3.1416, 3.1416, 3.1416, 3.1416, 3.1415, 3.1415, 3.1416}},
    {-3.141592653589793, 4, {-3.1416, -3.1416, -3.1416, -3.1416, -3.1415, -3.1416, -3.1415}},
    {123456789.12345679, -3, {123457000.0, 123457000.0, 123457000.0, 123457000.0, 123456000.0, 123456000.0, 123457000.0}},
    {1250.0, -2, {1200.0, 1200.0, 1300.0, 1300.0, 1200.0, 1200.0, 1300.0}},
    {-1250.0, -2, {-1200.0, -1200.0, -1200.0, -1300.0, -1200.0, -1300.0, -1200.0}},
    {1350.0, -2, {1400.0, 1400.0, 1400.0, 1400.0, 1300.0, 1300.0, 1400.0}},
    {15.0, -1, {20.0, 20.0, 20.0, 20.0, 10.0, 10.0, 20.0}},
    {25.0, -1, {20.0, 20.0, 30.0, 30.0, 20.0, 20.0, 30.0}},
    {-25.0, -1, {-20.0, -20.0, -20.0, -30.0, -20.0, -30.0, -20.0}},
    {0.001, 2, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01}},
    {-0.001, 2, {-0.0, -0.0, -0.0, -0.0, -0.0, -0.01, -0.0}},
    {0.005, 2, {0.01, 0.0, 0.01, 0.01, 0.0, 0.0, 0.01}},
    {0.005, 2, {0.01, 0.0, 0.01, 0.01, 0.0, 0.0, 0.01}},
    {-0.005, 2, {-0.01, -0.0, -0.01, -0.01, -0.0, -0.01, -0.0}},
    {1e+22, -22, {1e+22, 1e+22, 1e+22, 1e+22, 1e+22, 1e+22, 1e+22}},
    {1e+22, -21, {1e+22, 1e+22, 1e+22, 1e+22, 1e+22, 1e+22, 1e+22}},
    {1e+23, -23, {1e+23, 1e+23, 1e+23, 1e+23, 0.0, 0.0, 1e+23}},
    {5e+22, -23, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+23}},
    {1.5e+300, -300, {2e+300, 1.0000000000000002e+300, 2e+300, 2e+300, 1e+300, 1e+300, 2e+300}},
    {2.5e-300, 300, {2e-300, 2.9999999999999996e-300, 2e-300, 2e-300, 2e-300, 2e-300, 3e-300}},
    {5e-324, 323, {0.0, 5e-324, 0.0, 0.0, 0.0, 0.0, 1e-323}},
    {1.5e-323, 323, {1e-323, 1.5e-323, 1e-323, 1e-323, 1e-323, 1e-323, 2e-323}},
    {5e-324, 0, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}},
    {-5e-324, 0, {-0.0, -0.0, -0.0, -0.0, -0.0, -1.0, -0.0}},
    {2.2250738585072014e-308, 308, {2e-308, 2.0000000000000003e-308, 2e-308, 2e-308, 2e-308, 2e-308, 3e-308}},
    {1.7976931348623157e+308, -307, {kInf, kInf, kInf, kInf, 1.7e+308, 1.7e+308, kInf}},
    {1.7976931348623157e+308, -300, {1.79769313e+308, 1.7976931300000004e+308, 1.79769313e+308, 1.79769313e+308, 1.79769313e+308, 1.79769313e+308, kInf}},
    {0.12413, 5, {0.12413, 0.12413, 0.12413, 0.12413, 0.12413, 0.12413, 0.12414}},
    {0.086955, 5, {0.08696, 0.08696, 0.08696, 0.08696, 0.08695, 0.08695, 0.08696}},
    {0.086965, 5, {0.08697, 0.08696, 0.08697, 0.08697, 0.08696, 0.08696, 0.08697}},
    {0.1059, 5, {0.1059, 0.1059, 0.1059, 0.1059, 0.10589, 0.10589, 0.1059}},
    {0.1059, 5, {0.1059, 0.1059, 0.1059, 0.1059, 0.10589, 0.10589, 0.1059}},
    {0.105895, 5, {0.1059, 0.1059, 0.1059, 0.1059, 0.10589, 0.10589, 0.1059}},
    {5e-06, 5, {1e-05, 0.0, 1e-05, 1e-05, 0.0, 0.0, 1e-05}},
    {1.5e-05, 5, {2e-05, 2e-05, 2e-05, 2e-05, 1e-05, 1e-05, 2e-05}},
    {5e-06, 5, {1e-05, 0.0, 1e-05, 1e-05, 0.0, 0.0, 1e-05}},
    {2.5e-05, 5, {3e-05, 2e-05, 3e-05, 3e-05, 2e-05, 2e-05, 3e-05}},
    {0.15, 1, {0.1, 0.2, 0.1, 0.1, 0.1, 0.1, 0.2}},
    {0.25, 1, {0.2, 0.2, 0.3, 0.3, 0.2, 0.2, 0.3}},
    {0.35, 1, {0.3, 0.4, 0.3, 0.3, 0.3, 0.3, 0.4}},
    {0.45, 1, {0.5, 0.4, 0.5, 0.5, 0.4, 0.4, 0.5}},
    {1.0000000000000002e+16, -1, {1e+16, 1e+16, 1e+16, 1e+16, 1e+16, 1e+16, 1.000000000000001e+16}},
    {9007199254740994.0, 0, {9007199254740994.0, 9007199254740994.0, 9007199254740994.0, 9007199254740994.0, 9007199254740994.0, 9007199254740994.0, 9007199254740994.0}},
    {4503599627370497.0, 0, {4503599627370497.0, 4503599627370497.0, 4503599627370497.0, 4503599627370497.0, 4503599627370497.0, 4503599627370497.0, 4503599627370497.0}},
    {4503599627370498.0, 0, {4503599627370498.0, 4503599627370498.0, 4503599627370498.0, 4503599627370498.0, 4503599627370498.0, 4503599627370498.0, 4503599627370498.0}},
    {0.7, 20, {0.7, 0.7, 0.7, 0.7, 0.7, 0.7, 0.7}},
    {0.7, 17, {0.7, 0.7, 0.7, 0.7, 0.7, 0.7, 0.7}},
    {0.7, 300, {0.7, 0.6999999999999998, 0.7, 0.7, 0.7, 0.7, 0.7}},
    {0.7, -300, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+300}},
    {0.7, -330, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, kInf}},
    {-0.7, -400, {-0.0, -0.0, -0.0, -0.0, -0.0, -kInf, -0.0}},
    {123.456, -400, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, kInf}},
    {123.456, 400, {123.456, 123.456, 123.456, 123.456, 123.456, 123.456, 123.456}},
    {1e-320, 321, {1e-320, 1e-320, 1e-320, 1e-320, 9e-321, 9e-321, 1e-320}},
    {1e-320, 319, {0.0, 1e-320, 0.0, 0.0, 0.0, 0.0, 1e-319}},
    {0.0, 2, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
    {0.027100528898504894, 2, {0.03, 0.03, 0.03, 0.03, 0.02, 0.02, 0.03}},
    {0.06154544446279677, 2, {0.06, 0.06, 0.06, 0.06, 0.06, 0.06, 0.07}},
    {0.10532511432365514, 2, {0.11, 0.11, 0.11, 0.11, 0.1, 0.1, 0.11}},
    {0.16096930626682554, 2, {0.16, 0.16, 0.16, 0.16, 0.16, 0.16, 0.17}},
    {0.23169336852789435, 2, {0.23, 0.23, 0.23, 0.23, 0.23, 0.23, 0.24}},
    {0.3215840257202206, 2, {0.32, 0.32, 0.32, 0.32, 0.32, 0.32, 0.33}},
    {0.43583552644200935, 2, {0.44, 0.44, 0.44, 0.44, 0.43, 0.43, 0.44}},
    {0.581049788133882, 2, {0.58, 0.58, 0.58, 0.58, 0.58, 0.58, 0.59}},
    {0.7656178827803108, 2, {0.77, 0.77, 0.77, 0.77, 0.76, 0.76, 0.77}},
    {1.0002049072538155, 2, {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.01}},
    {6.403494451225773, -5, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 100000.0}},
    {5.351363911030412e-125, -112, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+112}},
    {-0.45245450000000004, 6, {-0.452455, -0.452455, -0.452455, -0.452455, -0.452454, -0.452455, -0.452454}},
    {-6.263819134995136e-07, 12, {-6.26382e-07, -6.26382e-07, -6.26382e-07, -6.26382e-07, -6.26381e-07, -6.26382e-07, -6.26381e-07}},
    {0.00017010445153616916, 8, {0.0001701, 0.0001701, 0.0001701, 0.0001701, 0.0001701, 0.0001701, 0.00017011}},
    {-60160.149999999994, 1, {-60160.1, -60160.2, -60160.1, -60160.1, -60160.1, -60160.2, -60160.1}},
    {-0.02879795, 7, {-0.0287979, -0.028798, -0.0287979, -0.0287979, -0.0287979, -0.028798, -0.0287979}},
    {-1.615186875915453e-124, 115, {-0.0, -0.0, -0.0, -0.0, -0.0, -1e-115, -0.0}},
    {3.463448838570137e+186, -127, {3.463448838570137e+186, 3.463448838570137e+186, 3.463448838570137e+186, 3.463448838570137e+186, 3.463448838570137e+186, 3.463448838570137e+186, 3.463448838570137e+186}},
    {5447.245000000001, 2, {5447.25, 5447.25, 5447.25, 5447.25, 5447.24, 5447.24, 5447.25}},
    {0.0024989949999999995, 8, {0.00249899, 0.00249899, 0.00249899, 0.00249899, 0.00249899, 0.00249899, 0.002499}},
    {-2.3182494805618233e+291, 27, {-2.3182494805618233e+291, -kInf, -2.3182494805618233e+291, -2.3182494805618233e+291, -2.3182494805618233e+291, -2.3182494805618233e+291, -2.3182494805618233e+291}},
    {0.004044835, 8, {0.00404484, 0.00404484, 0.00404484, 0.00404484, 0.00404483, 0.00404483, 0.00404484}},
    {0.0868265, 6, {0.086827, 0.086826, 0.086827, 0.086827, 0.086826, 0.086826, 0.086827}},
    {-3680.725, 2, {-3680.72, -3680.72, -3680.72, -3680.72, -3680.72, -3680.73, -3680.72}},
    {-266.56850000000003, 3, {-266.569, -266.568, -266.569, -266.569, -266.568, -266.569, -266.568}},
    {-0.3210245, 6, {-0.321024, -0.321024, -0.321024, -0.321024, -0.321024, -0.321025, -0.321024}},
    {-0.08352414999999999, 7, {-0.0835241, -0.0835241, -0.0835241, -0.0835241, -0.0835241, -0.0835242, -0.0835241}},
    {-8.566505616236071e+129, -127, {-8.57e+129, -8.570000000000004e+129, -8.57e+129, -8.57e+129, -8.56e+129, -8.57e+129, -8.56e+129}},
    {0.005964755, 8, {0.00596476, 0.00596476, 0.00596476, 0.00596476, 0.00596475, 0.00596475, 0.00596476}},
    {-9723645.057364712, -4, {-9720000.0, -9720000.0, -9720000.0, -9720000.0, -9720000.0, -9730000.0, -9720000.0}},
    {0.9348414999999999, 6, {0.934841, 0.934841, 0.934841, 0.934841, 0.934841, 0.934841, 0.934842}},
    {16719.75, 1, {16719.8, 16719.8, 16719.8, 16719.8, 16719.7, 16719.7, 16719.8}},
    {8717.185000000001, 2, {8717.19, 8717.19, 8717.19, 8717.19, 8717.18, 8717.18, 8717.19}},
    {-6586.774999999999, 2, {-6586.77, -6586.77, -6586.77, -6586.77, -6586.77, -6586.78, -6586.77}},
    {8970.849999999999, 1, {8970.8, 8970.8, 8970.8, 8970.8, 8970.8, 8970.8, 8970.9}},
    {379263.50000000006, 0, {379264.0, 379264.0, 379264.0, 379264.0, 379263.0, 379263.0, 379264.0}},
    {-5.354631411907421e+176, 312, {-5.354631411907421e+176, -5.354631411907421e+176, -5.354631411907421e+176, -5.354631411907421e+176, -5.354631411907421e+176, -5.354631411907421e+176, -5.354631411907421e+176}},
    {-0.01260785, 7, {-0.0126079, -0.0126078, -0.0126079, -0.0126079, -0.0126078, -0.0126079, -0.0126078}},
    {-9427.984999999999, 2, {-9427.98, -9427.98, -9427.98, -9427.98, -9427.98, -9427.99, -9427.98}},
    {-0.6270165, 6, {-0.627016, -0.627016, -0.627016, -0.627016, -0.627016, -0.627017, -0.627016}},
    {78665.987028093, 11, {78665.987028093, 78665.987028093, 78665.987028093, 78665.987028093, 78665.987028093, 78665.987028093, 78665.987028093}},
    {-3.500719350554717e-07, 8, {-3.5e-07, -3.5e-07, -3.5e-07, -3.5e-07, -3.5e-07, -3.6e-07, -3.5e-07}},
    {0.002562876585321505, 1, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1}},
    {-3.512225054067367e+36, 233, {-3.512225054067367e+36, -3.512225054067367e+36, -3.512225054067367e+36, -3.512225054067367e+36, -3.512225054067367e+36, -3.512225054067367e+36, -3.512225054067367e+36}},
    {0.004541274999999999, 8, {0.00454127, 0.00454127, 0.00454127, 0.00454127, 0.00454127, 0.00454127, 0.00454128}},
    {5.884669623310616e-270, -250, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+250}},
    {0.0012386749999999998, 8, {0.00123867, 0.00123867, 0.00123867, 0.00123867, 0.00123867, 0.00123867, 0.00123868}},
    {-67248.04999999999, 1, {-67248.0, -67248.0, -67248.0, -67248.0, -67248.0, -67248.1, -67248.0}},
    {1.3242060233286585e+131, -274, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+274}},
    {2.2074734068424573, 9, {2.207473407, 2.207473407, 2.207473407, 2.207473407, 2.207473406, 2.207473406, 2.207473407}},
    {-1.741173982052164e-288, 181, {-0.0, -0.0, -0.0, -0.0, -0.0, -1e-181, -0.0}},
    {9314.605, 2, {9314.6, 9314.6, 9314.6, 9314.6, 9314.6, 9314.6, 9314.61}},
    {-0.009387900216719383, -3, {-0.0, -0.0, -0.0, -0.0, -0.0, -1000.0, -0.0}},
    {-1.6179451219986186e-67, 192, {-1.6179451219986186e-67, -1.6179451219986186e-67, -1.6179451219986186e-67, -1.6179451219986186e-67, -1.6179451219986186e-67, -1.6179451219986186e-67, -1.6179451219986186e-67}},
    {2.757989296269003e+46, 12, {2.757989296269003e+46, 2.757989296269003e+46, 2.757989296269003e+46, 2.757989296269003e+46, 2.757989296269003e+46, 2.757989296269003e+46, 2.757989296269003e+46}},
    {-120752.5, 0, {-120752.0, -120752.0, -120752.0, -120753.0, -120752.0, -120753.0, -120752.0}},
    {7145.395000000001, 2, {7145.4, 7145.4, 7145.4, 7145.4, 7145.39, 7145.39, 7145.4}},
    {-0.5786715, 6, {-0.578672, -0.578672, -0.578672, -0.578672, -0.578671, -0.578672, -0.578671}},
    {-0.009338844999999998, 8, {-0.00933884, -0.00933884, -0.00933884, -0.00933884, -0.00933884, -0.00933885, -0.00933884}},
    {-493835.5, 0, {-493836.0, -493836.0, -493835.0, -493836.0, -493835.0, -493836.0, -493835.0}},
    {-481.6911582671284, 1, {-481.7, -481.7, -481.7, -481.7, -481.6, -481.7, -481.6}},
    {-92.02815, 4, {-92.0281, -92.0282, -92.0281, -92.0281, -92.0281, -92.0282, -92.0281}},
    {152.33149999999998, 3, {152.331, 152.331, 152.331, 152.331, 152.331, 152.331, 152.332}},
    {9.614365774987513e-09, 8, {1e-08, 1e-08, 1e-08, 1e-08, 0.0, 0.0, 1e-08}},
    {1.423374553591503e-122, -155, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e+155}},
    {-9.508614186681605e-09, 9, {-1e-08, -1e-08, -1e-08, -1e-08, -9e-09, -1e-08, -9e-09}},
    {-4.402007755320793e+215, 52, {-4.402007755320793e+215, -4.402007755320793e+215, -4.402007755320793e+215, -4.402007755320793e+215, -4.402007755320793e+215, -4.402007755320793e+215, -4.402007755320793e+215}},
    {-1.8320549999999998, 5, {-1.83205, -1.83205, -1.83205, -1.83205, -1.83205, -1.83206, -1.83205}},
    {195919.5, 0, {195920.0, 195920.0, 195920.0, 195920.0, 195919.0, 195919.0, 195920.0}},
};

// The gamma model of SPEC §5.2 for impact ε and d′, evaluated as the reference does.
Continuous wellbeing_model(double epsilon, double d_prime) {
    Continuous c;
    c.family = Family::gamma;
    c.p[0] = 1.325 * epsilon * epsilon - 9.475 * epsilon + 18.15;
    c.p[1] = std::exp(-2.65 - d_prime / 2) + 0.01;
    c.p[2] = -1;
    return c;
}

const BinSpec kWellbeingBins{-1.0, 1.0, 0.05, true};

struct PMax {
    double w = 0, prob = 0, risk = 0;
    std::size_t risk_bin = 0;
};

// PMax, prob and risk as SPEC §5.2 and §6 define them.
PMax pmax(const Bins& b, double d_prime) {
    PMax out;
    double u = 0.0, prob = 1.0;
    if (d_prime > 0) {
        const auto j = static_cast<std::size_t>(std::max_element(b.mass.begin(), b.mass.end()) - b.mass.begin());
        u = (b.mass[j] > 0.05 && b.mid[j] < 0.0) ? b.mid[j] : 0.0;
        prob = b.mass[j];
    }
    out.w = round_to(u, 5, Rounding::half_even);
    out.prob = round_to(prob, 5, Rounding::half_even_scaled);
    for (std::size_t i = 0; i < b.mass.size(); ++i) {
        if (!(b.lo[i] < 0.0)) continue;
        const double r = std::fabs(b.mass[i] * b.mid[i]);
        if (r > out.risk) {
            out.risk = r;
            out.risk_bin = i;
        }
    }
    return out;
}

}  // namespace

TEST_CASE("numerics: rounding modes are named exactly as the enum members") {
    for (std::size_t i = 0; i < std::size(kModes); ++i) {
        INFO(kModeNames[i]);
        const auto r = rounding_from_name(kModeNames[i]);
        REQUIRE(r.has_value());
        CHECK(*r == kModes[i]);
    }
    CHECK_FALSE(rounding_from_name("").has_value());
    CHECK_FALSE(rounding_from_name("Half_even").has_value());
    CHECK_FALSE(rounding_from_name("half-even").has_value());
    CHECK_FALSE(rounding_from_name("half_even ").has_value());
    CHECK_FALSE(rounding_from_name("half_down").has_value());
}

TEST_CASE("numerics: round_to equals Python round, numpy round and exact decimal rounding, bit for bit") {
    for (const RoundCase& c : kRoundCases)
        for (std::size_t m = 0; m < std::size(kModes); ++m) {
            const double got = round_to(c.x, c.digits, kModes[m]);
            INFO(kModeNames[m], " of ", c.x, " at ", c.digits, " digits: got ", got, ", expected ", c.expected[m]);
            CHECK(same_bits(got, c.expected[m]));
        }
}

TEST_CASE("numerics: round_to on the values named in the brief and SPEC §5") {
    CHECK(same_bits(round_to(-0.42500000000000004, 5, Rounding::half_even), -0.425));
    CHECK(same_bits(round_to(2.675, 2, Rounding::half_even), 2.67));
    CHECK(same_bits(round_to(2.5, 0, Rounding::half_even), 2.0));
    CHECK(same_bits(round_to(3.5, 0, Rounding::half_even), 4.0));
    CHECK(same_bits(round_to(0.125, 2, Rounding::half_even), 0.12));
    CHECK(same_bits(round_to(0.125, 2, Rounding::half_up), 0.13));
    CHECK(same_bits(round_to(-0.125, 2, Rounding::half_up), -0.12));
    CHECK(same_bits(round_to(-0.125, 2, Rounding::half_away), -0.13));
    CHECK(same_bits(round_to(0.15, 1, Rounding::half_even), 0.1));          // 0.1499999999999999944…
    CHECK(same_bits(round_to(0.15, 1, Rounding::half_even_scaled), 0.2));   // 0.15·10 is exactly 1.5
    // W after "+0.5" (SPEC §5.3) is stored as is; rounding it again must not move it.
    CHECK(same_bits(round_to(-0.475 + 0.5, 5, Rounding::half_even), 0.025));
    CHECK(same_bits(-0.475 + 0.5, 0.025000000000000022));
}

TEST_CASE("numerics: round_to's computation in doubles gives the exact decimal decision, bit for bit") {
    // round_to decides in doubles where that is exact and on the exact decimal expansion elsewhere
    // (round_exactly). Random values of every magnitude, and values at and around every kind of
    // tie and exact decimal, at every number of places the double path takes and a few it leaves.
    std::mt19937_64 random(20261222);
    std::vector<double> xs{0.5, 1.5, 2.5, -2.5, 0.125, -0.125, 2.675, 0.15, -0.525, 0.025000000000000022, 1e-5, 123456.785,
                           4503599627370495.5, 4503599627370496.0, 0x1p-899, 0x1p-901, 9.999999999999999e21};
    for (int i = 0; i < 4000; ++i) {
        const double mantissa = std::uniform_real_distribution<double>(-1.0, 1.0)(random);
        xs.push_back(std::ldexp(mantissa, std::uniform_int_distribution<int>(-80, 80)(random)));
        // k + ½ (and k exactly) at 10^-d, as a double and its neighbours: the ties a double can hold or nearly hold.
        const int d = std::uniform_int_distribution<int>(0, 8)(random);
        const double k = std::floor(std::ldexp(std::fabs(mantissa), 20));
        for (const double q : {(k + 0.5) / std::pow(10.0, d), k / std::pow(10.0, d)})
            for (const double y : {q, std::nextafter(q, 0.0), std::nextafter(q, 1e300), -q}) xs.push_back(y);
    }
    std::size_t checked = 0;
    for (const double x : xs)
        for (int digits = -2; digits <= 24; ++digits)
            for (std::size_t m = 0; m < std::size(kModes); ++m) {
                if (kModes[m] == Rounding::half_even_scaled) continue;
                const double fast = round_to(x, digits, kModes[m]), exact = round_exactly(x, digits, kModes[m]);
                if (!same_bits(fast, exact)) {
                    INFO(kModeNames[m], " of ", x, " at ", digits, " digits: ", fast, " in doubles, ", exact, " exactly");
                    CHECK(same_bits(fast, exact));
                }
                ++checked;
            }
    CHECK(checked > 1'000'000);
}

TEST_CASE("numerics: round_to on special values and extreme digit counts") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (Rounding m : kModes) {
        CHECK(std::isnan(round_to(nan, 2, m)));
        CHECK(same_bits(round_to(kInf, 2, m), kInf));
        CHECK(same_bits(round_to(-kInf, -2, m), -kInf));
        CHECK(same_bits(round_to(0.0, 3, m), 0.0));
        CHECK(same_bits(round_to(-0.0, 3, m), -0.0));
        for (int digits : {INT_MIN, -100000, -331, 331, 100000, INT_MAX}) {
            INFO("digits ", digits);
            const double r = round_to(0.7, digits, m);
            CHECK_FALSE(std::isnan(r));
        }
    }
    CHECK(same_bits(round_to(0.7, INT_MAX, Rounding::half_even), 0.7));
    CHECK(same_bits(round_to(0.7, INT_MIN, Rounding::half_even), 0.0));
    CHECK(same_bits(round_to(-0.7, INT_MIN, Rounding::half_even), -0.0));
    CHECK(same_bits(round_to(0.7, INT_MIN, Rounding::ceil), kInf));
    CHECK(same_bits(round_to(-0.7, INT_MIN, Rounding::floor), -kInf));
    CHECK(same_bits(round_to(0.7, INT_MIN, Rounding::half_even_scaled), 0.0));
    CHECK(same_bits(round_to(0.7, INT_MAX, Rounding::half_even_scaled), 0.7));
    // Python raises OverflowError here; the double nearest to 2e308 is +inf.
    CHECK(same_bits(round_to(1.7976931348623157e308, -308, Rounding::half_even), kInf));
    CHECK(same_bits(round_to(-0.001, 2, Rounding::half_even), -0.0));
    CHECK(same_bits(round_to(-0.001, 2, Rounding::half_even_scaled), -0.0));
    CHECK(same_bits(round_to(-0.001, 2, Rounding::ceil), -0.0));
    CHECK(same_bits(round_to(-0.001, 2, Rounding::floor), -0.01));
}

TEST_CASE("numerics: the risk-threshold table of SPEC §6") {
    const double expected[11] = {0.0, 0.03, 0.06, 0.11, 0.16, 0.23, 0.32, 0.44, 0.58, 0.77, 1.0};
    for (int c = 0; c <= 10; ++c) {
        INFO("C_rp = ", c);
        const double raw = (std::exp(c / 4.17) - 1) / 10;
        CHECK(same_bits(std::rint(raw * 100) / 100, expected[c]));
        CHECK(same_bits(round_to(raw, 2, Rounding::half_even_scaled), expected[c]));
        CHECK(same_bits(round_to(raw, 2, Rounding::half_even), expected[c]));
    }
    // T_pos and T_neg are exactly the doubles of their decimal literals (SPEC §6).
    CHECK(same_bits((10 - 7) / 10.0, 0.3));
    CHECK(same_bits((7 - 10) / 10.0, -0.3));
}

TEST_CASE("numerics: bin edges over [-1, 1] in steps of 0.05, and their midpoints (SPEC §5.2)") {
    const auto edges = bin_edges(-1.0, 1.0, 0.05);
    REQUIRE(edges.ok());
    const std::vector<double>& e = edges.value();
    REQUIRE(e.size() == 41);
    for (int i = 0; i <= 40; ++i) {
        // The double nearest to (−100 + 5i)/100, i.e. numpy linspace(-1, 1, 41) rounded to 5 places.
        const double expected = (-100 + 5 * i) / 100.0;
        INFO("E_", i, " = ", e[static_cast<std::size_t>(i)]);
        CHECK(same_bits(e[static_cast<std::size_t>(i)], expected));
        CHECK(same_bits(e[static_cast<std::size_t>(i)],
                        round_to(-1.0 + i * (2.0 / 40), 5, Rounding::half_even_scaled) + 0.0));
    }
    CHECK(same_bits(e[20], 0.0));  // +0.0, not −0.0
    CHECK(same_bits(e[0], -1.0));
    CHECK(same_bits(e[40], 1.0));

    const auto bins = discretise(wellbeing_model(1, 1), kWellbeingBins);
    REQUIRE(bins.ok());
    const Bins& b = bins.value();
    REQUIRE(b.mid.size() == 40);
    CHECK(same_bits(b.mid[11], -0.42500000000000004));
    CHECK(same_bits(b.mid[13], -0.32499999999999996));
    CHECK(same_bits(b.mid[18], -0.07500000000000001));
    CHECK(same_bits(b.mid[28], 0.42500000000000004));  // the mirror images
    CHECK(same_bits(b.mid[26], 0.32499999999999996));
    CHECK(same_bits(b.mid[21], 0.07500000000000001));
    for (std::size_t i = 0; i < 40; ++i) {
        INFO("bin ", i);
        CHECK(same_bits(b.lo[i], e[i]));
        CHECK(same_bits(b.hi[i], e[i + 1]));
        CHECK(same_bits(b.mid[i], (e[i] + e[i + 1]) / 2));
        // W = round(m_i, 5) is the double nearest to the 3-decimal midpoint.
        const double three_places = (-975 + 50 * static_cast<int>(i)) / 1000.0;
        CHECK(same_bits(round_to(b.mid[i], 5, Rounding::half_even), three_places));
    }
}

TEST_CASE("numerics: bin edges are computed in decimal") {
    auto e = bin_edges(0.0, 1.0, 0.1);
    REQUIRE(e.ok());
    REQUIRE(e->size() == 11);
    for (int i = 0; i <= 10; ++i) CHECK(same_bits(e.value()[static_cast<std::size_t>(i)], i / 10.0));
    CHECK(same_bits(e.value()[3], 0.3));  // not 0.30000000000000004

    e = bin_edges(0.1, 0.7, 0.2);
    REQUIRE(e.ok());
    REQUIRE(e->size() == 4);
    CHECK(same_bits(e.value()[1], 0.3));
    CHECK(same_bits(e.value()[2], 0.5));
    CHECK(same_bits(e.value()[3], 0.7));

    e = bin_edges(-2.5, 1e3, 2.5);  // mixed exponents: "−2.5" and "2.5", ending at "1e+03"
    REQUIRE(e.ok());
    REQUIRE(e->size() == 402);
    CHECK(same_bits(e.value()[1], 0.0));
    CHECK(same_bits(e.value()[401], 1000.0));

    e = bin_edges(1e-30, 1.0, 0.5);  // exponents 30 places apart
    REQUIRE(e.ok());
    REQUIRE(e->size() == 3);
    CHECK(same_bits(e.value()[0], 1e-30));
    CHECK(same_bits(e.value()[1], 0.5));
    CHECK(same_bits(e.value()[2], 1.0));

    e = bin_edges(1e20, 1e20 + 65536 * 4, 65536);
    REQUIRE(e.ok());
    CHECK(e->size() == 5);

    // The last edge is `to`, even when the decimal sum would give a neighbouring double.
    e = bin_edges(0.0, 0.30000000000000004, 0.1);
    REQUIRE(e.ok());
    REQUIRE(e->size() == 4);
    CHECK(same_bits(e->back(), 0.30000000000000004));

    e = bin_edges(0.0, 100000.0, 1.0);  // the most bins allowed
    REQUIRE(e.ok());
    CHECK(e->size() == 100001);
}

TEST_CASE("numerics: invalid bins and distributions are errors that say what is wrong") {
    const auto fails_with = [](const Result<Bins>& r, const std::string& words) {
        REQUIRE_FALSE(r.ok());
        INFO(r.error().message);
        CHECK(r.error().message.find(words) != std::string::npos);
        CHECK(r.error().message.back() == '.');
    };
    const Continuous ok = wellbeing_model(1, 1);
    const double nan = std::numeric_limits<double>::quiet_NaN();

    fails_with(discretise(ok, {-1, 1, 0, true}), "bin width");
    fails_with(discretise(ok, {-1, 1, -0.05, true}), "bin width");
    fails_with(discretise(ok, {-1, 1, nan, true}), "bin width");
    fails_with(discretise(ok, {-1, 1, kInf, true}), "bin width");
    fails_with(discretise(ok, {nan, 1, 0.05, true}), "`from`");
    fails_with(discretise(ok, {-kInf, 1, 0.05, true}), "`from`");
    fails_with(discretise(ok, {-1, kInf, 0.05, true}), "`to`");
    fails_with(discretise(ok, {1, -1, 0.05, true}), "must be less than");
    fails_with(discretise(ok, {1, 1, 0.05, true}), "must be less than");
    fails_with(discretise(ok, {0, 1, 0.3, true}), "whole number");
    fails_with(discretise(ok, {0, 1, 0.7, true}), "whole number");
    fails_with(discretise(ok, {0, 1, 3, true}), "whole number");
    fails_with(discretise(ok, {0, 1, 1e-6, true}), "more than 100000 bins");
    fails_with(discretise(ok, {0, 100001, 1, true}), "more than 100000 bins");
    fails_with(discretise(ok, {-1e300, 1e300, 1e-300, true}), "more than 100000 bins");
    fails_with(discretise(ok, {1e20, 1e20 + 32768, 8192, true}), "same double");  // ulp(1e20) = 16384

    const auto with = [&](Family f, double p0, double p1, double p2, double p3) {
        Continuous c;
        c.family = f;
        c.p[0] = p0;
        c.p[1] = p1;
        c.p[2] = p2;
        c.p[3] = p3;
        return discretise(c, kWellbeingBins);
    };
    fails_with(with(Family::gamma, 0, 1, -1, 0), "gamma shape");
    fails_with(with(Family::gamma, -2, 1, -1, 0), "gamma shape");
    fails_with(with(Family::gamma, nan, 1, -1, 0), "gamma shape");
    fails_with(with(Family::gamma, kInf, 1, -1, 0), "gamma shape");
    fails_with(with(Family::gamma, 1e7, 1, -1, 0), "at most 1e6");  // Boost would take minutes
    fails_with(with(Family::beta, 1e-300, 1e20, 0, 1), "beta b");
    fails_with(with(Family::gamma, 2, 0, -1, 0), "gamma scale");
    fails_with(with(Family::gamma, 2, -kInf, -1, 0), "gamma scale");
    fails_with(with(Family::gamma, 2, 1, nan, 0), "gamma loc");
    fails_with(with(Family::normal, nan, 1, 0, 0), "normal mean");
    fails_with(with(Family::normal, 0, 0, 0, 0), "normal sd");
    fails_with(with(Family::normal, 0, -1, 0, 0), "normal sd");
    fails_with(with(Family::beta, 0, 1, 0, 1), "beta a");
    fails_with(with(Family::beta, 1, -1, 0, 1), "beta b");
    fails_with(with(Family::beta, 1, 1, nan, 1), "beta lo");
    fails_with(with(Family::beta, 1, 1, 0, kInf), "beta hi");
    fails_with(with(Family::beta, 1, 1, 1, 1), "greater than its lo");
    fails_with(with(Family::beta, 1, 1, 1, 0), "greater than its lo");
    fails_with(with(Family::beta, 1, 1, -1e308, 1e308), "greater than its lo");  // hi − lo overflows
    // The density at a pole (gamma with shape < 1 at its loc, the midpoint of [-2, 0]) is an error.
    Continuous pole;
    pole.family = Family::gamma;
    pole.p[0] = 0.5;
    pole.p[1] = 1;
    pole.p[2] = -1;
    fails_with(discretise(pole, {-2, 0, 2, false}), "density");
}

TEST_CASE("numerics: normal, beta and density bins") {
    Continuous n;
    n.family = Family::normal;
    n.p[0] = 0;
    n.p[1] = 1;
    auto r = discretise(n, {-8, 8, 0.5, true});
    REQUIRE(r.ok());
    REQUIRE(r->mass.size() == 32);
    double total = 0;
    for (std::size_t i = 0; i < 32; ++i) {
        total += r->mass[i];
        CHECK(r->mass[i] == doctest::Approx(r->mass[31 - i]).epsilon(1e-12));  // symmetric
    }
    CHECK(total == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(r->mass[16] == doctest::Approx(0.19146246127401312).epsilon(1e-14));  // Φ(0.5) − Φ(0)

    auto d = discretise(n, {-8, 8, 0.5, false});
    REQUIRE(d.ok());
    CHECK(d->mass[16] == doctest::Approx(0.5 * std::exp(-0.03125) / std::sqrt(2 * std::numbers::pi)).epsilon(1e-14));

    Continuous b;  // beta(1, 1) on [2, 4] is uniform: every bin of width 0.5 holds a quarter
    b.family = Family::beta;
    b.p[0] = 1;
    b.p[1] = 1;
    b.p[2] = 2;
    b.p[3] = 4;
    r = discretise(b, {1, 5, 0.5, true});
    REQUIRE(r.ok());
    const double uniform[8] = {0, 0, 0.25, 0.25, 0.25, 0.25, 0, 0};
    for (std::size_t i = 0; i < 8; ++i) CHECK(r->mass[i] == doctest::Approx(uniform[i]).epsilon(1e-15));
    d = discretise(b, {1, 5, 0.5, false});
    REQUIRE(d.ok());
    for (std::size_t i = 0; i < 8; ++i) CHECK(d->mass[i] == doctest::Approx(uniform[i]).epsilon(1e-15));

    Continuous b2 = b;  // beta(2, 3) on [0, 1]: CDF(x) = 6x²/2 − 8x³/3 + 3x⁴/4 … = x²(6 − 8x + 3x²)
    b2.p[0] = 2;
    b2.p[1] = 3;
    b2.p[2] = 0;
    b2.p[3] = 1;
    r = discretise(b2, {0, 1, 0.25, true});
    REQUIRE(r.ok());
    const auto cdf = [](double x) { return x * x * (6 - 8 * x + 3 * x * x); };
    for (std::size_t i = 0; i < 4; ++i)
        CHECK(r->mass[i] == doctest::Approx(cdf(0.25 * static_cast<double>(i + 1)) - cdf(0.25 * static_cast<double>(i))).epsilon(1e-14));

    Continuous g = wellbeing_model(2, 1);  // gamma density bins approximate the masses
    d = discretise(g, {-1, 1, 0.001, false});
    r = discretise(g, {-1, 1, 0.001, true});
    REQUIRE(d.ok());
    REQUIRE(r.ok());
    double gamma_total = 0;
    for (std::size_t i = 0; i < r->mass.size(); ++i) {
        gamma_total += r->mass[i];
        if (r->mass[i] > 1e-4) CHECK(d->mass[i] == doctest::Approx(r->mass[i]).epsilon(1e-4));
    }
    CHECK(gamma_total == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("numerics: discretise never lets a NaN or an exception out") {
    const double values[] = {5e-324, 1e-300, 1e-20, 1e-3, 0.5, 1, 7, 1e3, 1e20, 1e300, 1.7976931348623157e308};
    const BinSpec specs[] = {{-1, 1, 0.05, true}, {-1e3, 1e3, 1, true}, {-1, 1, 0.05, false}};
    std::size_t ok = 0, failed = 0;
    for (double a : values)
        for (double s : values)
            for (const BinSpec& spec : specs) {
                for (Family f : {Family::gamma, Family::normal, Family::beta}) {
                    Continuous c;
                    c.family = f;
                    c.p[0] = f == Family::normal ? -a : a;
                    c.p[1] = s;
                    c.p[2] = -1;  // gamma loc, beta lo
                    c.p[3] = 1;   // beta hi
                    const auto r = discretise(c, spec);
                    if (!r.ok()) {
                        ++failed;
                        CHECK_FALSE(r.error().message.empty());
                        continue;
                    }
                    ++ok;
                    INFO("family ", static_cast<int>(f), " p0 ", c.p[0], " p1 ", s);
                    CHECK(std::all_of(r->mass.begin(), r->mass.end(), [](double m) { return std::isfinite(m); }));
                }
            }
    CHECK(ok > 0);
    MESSAGE("extreme parameters: ", ok, " discretised, ", failed, " reported as errors");
}

TEST_CASE("numerics: the shape of the wellbeing model (SPEC §5.2)") {
    CHECK(same_bits(wellbeing_model(1, 0).p[0], 9.999999999999998));
    CHECK(same_bits(wellbeing_model(2, 0).p[0], 4.5));
    CHECK(same_bits(wellbeing_model(3, 0).p[0], 1.6499999999999986));
}

TEST_CASE("numerics: PMax, prob and risk of SPEC §5.4") {
    struct Row {
        double epsilon, d_prime, pmax, prob, risk;
    };
    const Row rows[] = {
        {1, 0.125, -0.325, 0.08596, 0.03195755441177648},   {1, 0.25, -0.325, 0.09034, 0.03610799589412553},
        {1, 0.375, -0.375, 0.09577, 0.040705133169581686},  {1, 0.625, -0.425, 0.1059, 0.05035353396724259},
        {1, 0.75, -0.475, 0.11211, 0.056140379427715215},   {1, 1, -0.525, 0.12413, 0.06752072984624001},
        {1, 1.25, -0.575, 0.13696, 0.07891875882229892},    {1, 2.125, -0.675, 0.18777, 0.12910981463020108},
        {1, 3, -0.775, 0.25005, 0.19378793068606937},       {2, 0.125, -0.725, 0.13549, 0.09994190554321035},
        {2, 0.25, -0.725, 0.14149, 0.10819407806228214},    {2, 1, -0.825, 0.19367, 0.15977608568318571},
        {2, 2.125, -0.875, 0.29484, 0.257983735268082},     {2, 3, -0.925, 0.36082, 0.3337554468860557},
        {3, 0.125, -0.925, 0.26641, 0.24642776730492974},   {3, 1, -0.975, 0.35117, 0.3423908164066692},
        {3, 3, -0.975, 0.6819, 0.6648506841932246},         {1, 0, 0.0, 1.0, 0.02777534528752295},
    };
    double worst_risk = 0;
    for (const Row& row : rows) {
        INFO("epsilon ", row.epsilon, ", d' ", row.d_prime);
        const auto bins = discretise(wellbeing_model(row.epsilon, row.d_prime), kWellbeingBins);
        REQUIRE(bins.ok());
        const PMax p = pmax(bins.value(), row.d_prime);
        CHECK(same_bits(p.w, row.pmax));
        CHECK(same_bits(p.prob, row.prob));
        CHECK(std::fabs(p.risk - row.risk) <= 1e-12);
        worst_risk = std::max(worst_risk, std::fabs(p.risk - row.risk));
    }
    MESSAGE("SPEC §5.4: worst |risk − table| = ", worst_risk);
}

TEST_CASE("numerics: wellbeing distributions match the reference traces") {
    if (!ethos::test::need_medication_reference()) return;
    const std::filesystem::path dir = ethos::test::medication_traces();
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("case", 0) == 0 && entry.path().extension() == ".json") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::size_t candidates = 0;
    double worst_mass = 0, worst_relative = 0, worst_risk = 0;
    for (const auto& file : files) {
        std::ifstream in(file);
        const nlohmann::json trace = nlohmann::json::parse(in, nullptr, false);
        INFO("trace ", file.filename().string());
        REQUIRE_FALSE(trace.is_discarded());
        for (const auto& decision : trace.at("decisions"))
            for (const auto& c : decision.at("candidates")) {
                if (c.at("wellbeing_distribution_kind") != "gamma40") continue;
                const auto& model = c.at("wellbeing_model");
                const double epsilon = model.at("impact").get<double>();
                const double d_prime = model.at("d_prime").get<double>();
                INFO("step ", decision.at("step").get<int>(), ", ", c.at("action").get<std::string>(),
                     ": epsilon ", epsilon, ", d' ", d_prime);
                const auto bins = discretise(wellbeing_model(epsilon, d_prime), kWellbeingBins);
                REQUIRE(bins.ok());
                const auto& expected = c.at("wellbeing_distribution");
                REQUIRE(expected.size() == 40);
                for (std::size_t i = 0; i < 40; ++i) {
                    const double want = expected[i].get<double>(), got = bins->mass[i];
                    const double diff = std::fabs(got - want);
                    CHECK(diff <= 1e-12);
                    worst_mass = std::max(worst_mass, diff);
                    if (want > 1e-6) worst_relative = std::max(worst_relative, diff / want);
                }
                const PMax p = pmax(bins.value(), d_prime);
                CHECK(same_bits(p.w, model.at("pmax").get<double>()));
                CHECK(same_bits(p.prob, model.at("pmax_probability").get<double>()));
                const double risk_diff = std::fabs(p.risk - c.at("risk").get<double>());
                CHECK(risk_diff <= 1e-12);
                CHECK(p.risk_bin == c.at("risk_bin").get<std::size_t>());
                worst_risk = std::max(worst_risk, risk_diff);
                ++candidates;
            }
    }
    CHECK(candidates > 0);
    MESSAGE("traces: ", files.size(), " files, ", candidates, " gamma40 candidates; worst |mass diff| = ", worst_mass,
            " (relative ", worst_relative, " above 1e-6), worst |risk diff| = ", worst_risk);
}

}  // namespace ethos::num
