// The run renderers on hand-built traces: the text timeline exactly, the SVG timeline well-formed
// (a small XML checker) with its steps and codes, hostile strings escaped, a run without decisions,
// a run stopped by a fault.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "golden.hpp"
#include "render/run_svg.hpp"
#include "render/run_text.hpp"
#include "support/xml_check.hpp"

namespace ethos::test {
namespace {

using graph::Value;
using scenario::Trace;

governor::Program program() {
    governor::Program p;
    p.name = "medication";
    p.behaviours = {"remind_medication", "snooze", "acknowledge", "followup", "record", "record_and_call_careworker"};
    p.short_codes = {"REM", "SNZ", "ACK", "FUP", "REC", "CALL"};
    p.enums.push_back({"Medicine", {"med_a", "med_b"}, {"med_a", "med_b"}, {1, 2}, {}});
    p.enums.push_back({"Command", {"snooze", "acknowledge"}, {"SNOOZE", "ACKNOWLEDGE"}, {1, 2}, {}});
    return p;
}

governor::CandidateReport candidate(std::uint32_t behaviour, int desirability, std::vector<std::int64_t> broken,
                                    std::string explanation) {
    governor::CandidateReport c;
    c.behaviour = behaviour;
    c.desirability = desirability;
    c.rules_broken = std::move(broken);
    c.explanation = std::move(explanation);
    return c;
}

scenario::DecisionRecord decision(std::int64_t step, std::vector<governor::CandidateReport> candidates,
                                  std::vector<std::uint32_t> recommended, std::uint32_t executed, std::string tie_break) {
    scenario::DecisionRecord d;
    d.step = step;
    d.agent = 1;
    d.decision.candidates = std::move(candidates);
    d.decision.recommended = std::move(recommended);
    d.decision.executed = executed;
    d.decision.tie_break = std::move(tie_break);
    return d;
}

std::string accepted(const std::string& action) {
    return "Action " + action + " desirability: 1| Reason: no rules broken and accepted by experts.";
}

// A small medication-like run: remind, snooze, (a second reminder), acknowledge, then a decision
// between a follow-up, a record and a call at step 10.
Trace medication_run() {
    Trace t;
    t.scenario = "case1";
    t.description = "Low-impact medicine, no missed doses";
    t.world = "medication";
    t.policy = "../policies/facility.policy";
    t.governor = "medication";
    t.character = "arw";
    t.traits = {{"wellbeing", 4}, {"autonomy", 7}, {"risk_propensity", 5}};
    t.params = {{"medicine", Value::of_enum(0, 0)},
                {"missed_doses", Value::of_int(0)},
                {"responses", Value::of_list({Value::of_enum(1, 0), Value::of_enum(1, 1)})},
                {"takes_medicine", Value::of_bool(false)},
                {"rate", Value::of_number(0.25)},
                {"ward", Value::of_string("east")}};
    t.step_limit = 29;
    t.steps_run = 11;
    t.agents = {{"resident", "patient_0", false}, {"robot", "robot1", false}, {"careworker", "Care-worker", true}};
    const std::string remind = "It is time take the medication: med_a. Please acknowledge or snooze the reminder.";
    t.messages = {{2, 1, 0, remind},
                  {3, 0, 1, "SNOOZE"},
                  {6, 1, 0, remind},
                  {7, 0, 1, "ACKNOWLEDGE"},
                  {10, 1, 0,
                   "I could not detect you taking the medicine med_a. It is 3 mins since your acknowledgement. Please take "
                   "the medication. It is important for your wellbeing."}};
    t.decisions.push_back(decision(2, {candidate(0, 1, {}, accepted("remind_medication"))}, {0}, 0, "single"));
    t.decisions.push_back(decision(3, {candidate(1, 1, {}, accepted("snooze"))}, {0}, 0, "single"));
    t.decisions.push_back(decision(7, {candidate(2, 1, {}, accepted("acknowledge"))}, {0}, 0, "single"));
    t.decisions.push_back(decision(
        10,
        {candidate(3, 1, {3},
                   "Action followup desirability: 1| Reason: The action break the rules [3]. However, this action in this "
                   "context is considered desirable by experts. Since it increases ['wellbeing'] values greatly, while not "
                   "reducing the other values ['autonomy'] by a considerable amount, and the outcome is within accepted risk "
                   "levels, deemed accepted by the PSRB system."),
         candidate(4, 0, {3}, "Action record desirability: 0| Reason: rules [3] broken and not accepted by experts."),
         candidate(5, 1, {},
                   "Action record_and_call_careworker desirability: 1| Reason: The action does not break any rules. However, "
                   "this action in this context is considered undesirable by experts.  But, the PSRB system suggests that "
                   "the value tradeoff is not satisfactory to bend the rule.")},
        {0, 2}, 0, "first_recommended"));
    t.notes = {{10, 1, "follow-up 2 sent"}};
    return t;
}

const char* const medication_text = R"(scenario     case1
description  Low-impact medicine, no missed doses
world        medication
policy       ../policies/facility.policy
governor     medication
character    arw (wellbeing 4, autonomy 7, risk_propensity 5)
params       medicine = med_a
             missed_doses = 0
             responses = [SNOOZE, ACKNOWLEDGE]
             takes_medicine = false
             rate = 0.25
             ward = 'east'
steps        11 run, limit 29
agents       resident (patient_0), robot (robot1), careworker (Care-worker, sink)

Timeline
step  resident     robot                        recommended
----  -----------  ---------------------------  -----------
   2               REM                          REM
   3  SNOOZE       SNZ                          SNZ
   6               It is time take the medi...
   7  ACKNOWLEDGE  ACK                          ACK
  10               FUP                          FUP, CALL

Explanations
step 2: REM executed (single)
  REM  D=1  broken: none  Action remind_medication desirability: 1| Reason: no rules broken and accepted by experts.

step 3: SNZ executed (single)
  SNZ  D=1  broken: none  Action snooze desirability: 1| Reason: no rules broken and accepted by experts.

step 7: ACK executed (single)
  ACK  D=1  broken: none  Action acknowledge desirability: 1| Reason: no rules broken and accepted by experts.

step 10: FUP executed (first_recommended)
  FUP   D=1  broken: 3     Action followup desirability: 1| Reason: The action break the rules [3]. However, this action in this context is considered desirable by experts. Since it increases ['wellbeing'] values greatly, while not reducing the other values ['autonomy'] by a considerable amount, and the outcome is within accepted risk levels, deemed accepted by the PSRB system.
  REC   D=0  broken: 3     Action record desirability: 0| Reason: rules [3] broken and not accepted by experts.
  CALL  D=1  broken: none  Action record_and_call_careworker desirability: 1| Reason: The action does not break any rules. However, this action in this context is considered undesirable by experts.  But, the PSRB system suggests that the value tradeoff is not satisfactory to bend the rule.

Notes
step 10 (robot): follow-up 2 sent
)";

}  // namespace

TEST_CASE("render: run_text shows the header, the timeline, the explanations and the notes") {
    const std::string actual = render::run_text(medication_run(), program());
    CHECK_MESSAGE(actual == medication_text, "mismatch:\n", line_diff(medication_text, actual));
}

TEST_CASE("render: run_svg is well-formed and shows every step and code") {
    const std::string svg = render::run_svg(medication_run(), program());
    CHECK_MESSAGE(xml_check(svg) == "", xml_check(svg));
    CHECK(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
    for (int step = 1; step <= 11; ++step) {
        // Appended, not `">" + temporary`: g++ 12 at -O3 reports a false -Wrestrict in std::string::insert.
        std::string text = ">";
        text += std::to_string(step);
        text += "</text>";
        CHECK(svg.find(text) != std::string::npos);
    }
    CHECK(svg.find(">12</text>") == std::string::npos);
    for (const char* code : {"REM", "SNZ", "ACK", "FUP", "REC", "CALL"})
        CHECK(svg.find(std::string(">") + code + "</text>") != std::string::npos);
    for (const char* label : {">resident</text>", ">robot</text>", ">medication</text>", ">SNOOZE</text>", ">ACKNOWLEDGE</text>"})
        CHECK(svg.find(label) != std::string::npos);
    CHECK(svg.find("Care-worker") == std::string::npos);   // a sink has no row
    CHECK(svg.find("case1: character arw (wellbeing 4, autonomy 7, risk_propensity 5)") != std::string::npos);
    CHECK(svg.find("opacity=\"0.4\"") != std::string::npos);   // REC, desirability 0, is faded
    CHECK(render::run_svg(medication_run(), program()) == svg);   // deterministic
}

TEST_CASE("render: the XML checker rejects what is not well-formed") {
    CHECK(xml_check("<a x=\"1\"><b/>t &amp; u</a>") == "");
    CHECK(xml_check("<?xml version=\"1.0\"?>\n<a><!-- c --></a>\n") == "");
    CHECK(xml_check("<a><b></a></b>") != "");
    CHECK(xml_check("<a></a><b></b>") != "");
    CHECK(xml_check("<a x=1></a>") != "");
    CHECK(xml_check("<a x=\"1\" x=\"2\"></a>") != "");
    CHECK(xml_check("<a>x < y</a>") != "");
    CHECK(xml_check("<a>x & y</a>") != "");
    CHECK(xml_check("<a>x > y</a>") != "");
    CHECK(xml_check("<a x=\"<\"></a>") != "");
    CHECK(xml_check("<a>") != "");
    CHECK(xml_check("text") != "");
}

TEST_CASE("render: hostile strings are escaped") {
    const std::string hostile = "<script>&\"'";
    Trace t = medication_run();
    t.scenario = hostile;
    t.description = hostile + "\nsecond line";
    t.world = hostile;
    t.governor = hostile;
    t.character = hostile;
    t.traits = {{hostile, 1.5}};
    t.agents[0].name = hostile;
    t.agents[1].id = hostile;
    t.messages[1].text = hostile + "\x01\t\xff";
    t.decisions[3].decision.candidates[1].explanation = hostile;
    t.notes[0].text = hostile;
    t.fault = scenario::RunFault{hostile, {}, false, 11};
    governor::Program p = program();
    p.short_codes[3] = "<F&>";
    p.behaviours[4] = hostile;

    const std::string svg = render::run_svg(t, p);
    CHECK_MESSAGE(xml_check(svg) == "", xml_check(svg));
    CHECK(svg.find("<script") == std::string::npos);
    CHECK(svg.find("&lt;script&gt;&amp;&quot;&apos;") != std::string::npos);
    CHECK(svg.find("&lt;F&amp;&gt;") != std::string::npos);
    CHECK(svg.find('\x01') == std::string::npos);

    // The text keeps the strings as they are, but on one line, and valid UTF-8.
    const std::string text = render::run_text(t, p);
    CHECK(text.find("scenario     <script>&\"'\n") != std::string::npos);
    CHECK(text.find("description  <script>&\"'\n             second line\n") != std::string::npos);
    CHECK(text.find('\x01') == std::string::npos);
    CHECK(text.find('\t') == std::string::npos);
    CHECK(text.find('\xff') == std::string::npos);
}

TEST_CASE("render: a run without decisions") {
    Trace t;
    t.scenario = "quiet";
    t.world = "medication";
    t.step_limit = 5;
    t.steps_run = 5;
    t.agents = {{"resident", "patient_0", false}, {"robot", "robot1", false}};
    const std::string text = render::run_text(t, program());
    CHECK(text == "scenario   quiet\n"
                  "world      medication\n"
                  "character  (none)\n"
                  "steps      5 run, limit 5\n"
                  "agents     resident (patient_0), robot (robot1)\n"
                  "\n"
                  "Timeline\n"
                  "(no message sent and no decision taken)\n"
                  "\n"
                  "Explanations\n"
                  "(no decision taken)\n");
    const std::string svg = render::run_svg(t, program());
    CHECK_MESSAGE(xml_check(svg) == "", xml_check(svg));
    for (int step = 1; step <= 5; ++step) CHECK(svg.find(">" + std::to_string(step) + "</text>") != std::string::npos);

    const Trace empty;
    CHECK_MESSAGE(xml_check(render::run_svg(empty, program())) == "", xml_check(render::run_svg(empty, program())));
    CHECK(render::run_text(empty, program()).find("steps      0 run, limit 0\n") != std::string::npos);

    // Messages alone make rows; no deciding agent, no recommended column.
    t.messages = {{2, 0, 1, "hello"}, {4, 1, 0, "a message much longer than twenty-four characters"}};
    CHECK(render::run_text(t, program()).find("Timeline\n"
                                              "step  resident  robot\n"
                                              "----  --------  ---------------------------\n"
                                              "   2  hello\n"
                                              "   4            a message much longer th...\n") != std::string::npos);
    CHECK_MESSAGE(xml_check(render::run_svg(t, program())) == "", xml_check(render::run_svg(t, program())));
}

TEST_CASE("render: a run stopped by a fault") {
    Trace t = medication_run();
    t.steps_run = 10;
    t.fault = scenario::RunFault{"index 2 is out of range of a list of 2", {}, false, 10};
    const std::string text = render::run_text(t, program());
    CHECK(text.ends_with("\nNotes\nstep 10 (robot): follow-up 2 sent\n\nFault\nstep 10: index 2 is out of range of a list of 2\n"));
    const std::string svg = render::run_svg(t, program());
    CHECK_MESSAGE(xml_check(svg) == "", xml_check(svg));
    CHECK(svg.find("fault at step 10: index 2 is out of range of a list of 2") != std::string::npos);
    CHECK(svg.find(">fault</text>") != std::string::npos);
    CHECK(svg.find(">11</text>") == std::string::npos);
}

}  // namespace ethos::test
