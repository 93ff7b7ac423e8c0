// What the parser says when a `must` point fails: one message per rule of grammar.hpp.
#pragma once

#include "grammar/grammar.hpp"

namespace ethos::grammar {

template <typename Rule>
inline constexpr const char* error_message = nullptr;

// Rules that cannot fail still need an entry, because must<> instantiates raise() for them.
inline constexpr const char* cannot_fail = "internal parser error";
template <typename... R>
inline constexpr const char* error_message<pegtl::opt<R...>> = cannot_fail;
template <typename... R>
inline constexpr const char* error_message<pegtl::star<R...>> = cannot_fail;
template <>
inline constexpr const char* error_message<ws> = cannot_fail;

template <> inline constexpr const char* error_message<name> = "expected a name";
template <> inline constexpr const char* error_message<identifier> = "expected a name";
template <> inline constexpr const char* error_message<semi> = "expected `;`";
template <> inline constexpr const char* error_message<decl_end> = "expected `;` at the end of the declaration";
template <> inline constexpr const char* error_message<colon> = "expected `:`";
template <> inline constexpr const char* error_message<comma> = "expected `,`";
template <> inline constexpr const char* error_message<lbrace> = "expected `{`";
template <> inline constexpr const char* error_message<lparen> = "expected `(`";
template <> inline constexpr const char* error_message<lbracket> = "expected `[`";
template <> inline constexpr const char* error_message<langle> = "expected `<` after `list`";
template <> inline constexpr const char* error_message<equals> = "expected `=`";
template <> inline constexpr const char* error_message<body_open> = "expected `{` to open the body";
template <> inline constexpr const char* error_message<body_close> = "expected `}` to close the body, or another item";
template <> inline constexpr const char* error_message<block_close> = "expected a statement or `}`";
template <> inline constexpr const char* error_message<if_open> = "expected `{` to open a block";
template <> inline constexpr const char* error_message<nest<block>> = "expected `{` to open a block";
template <> inline constexpr const char* error_message<else_body> = "expected `if` or `{` after `else`";
template <> inline constexpr const char* error_message<exponent_digits> = "expected digits in the exponent";
template <> inline constexpr const char* error_message<number_end> =
    "a number cannot run into a letter or `_`: there are no hexadecimal or suffixed numbers (write 16, not 0x10)";
template <> inline constexpr const char* error_message<str_escape_char> =
    "unknown escape sequence; use \\\", \\\\, \\n, \\t, \\{ or \\}";
template <> inline constexpr const char* error_message<str_interp_close> = "expected `}` to close the interpolation";
template <> inline constexpr const char* error_message<str_close> = "expected `\"` to end the string";
template <> inline constexpr const char* error_message<range_close> = "expected `]` to close the range";
template <> inline constexpr const char* error_message<type_list_close> = "expected `>` to close `list<…>`";
template <> inline constexpr const char* error_message<type> = "expected a type";
template <> inline constexpr const char* error_message<expr> = "expected an expression";
template <> inline constexpr const char* error_message<unary> = "expected an operand";
template <> inline constexpr const char* error_message<nest<unary>> = "expected an operand after `-`";
template <> inline constexpr const char* error_message<product> = "expected an operand";
template <> inline constexpr const char* error_message<sum> = "expected an operand after the comparison";
template <> inline constexpr const char* error_message<not_expr> = "expected an operand";
template <> inline constexpr const char* error_message<nest<not_expr>> = "expected an operand after `not`";
template <> inline constexpr const char* error_message<and_expr> = "expected an operand after `or`";
template <> inline constexpr const char* error_message<or_expr> = "expected an operand after `??`";
template <> inline constexpr const char* error_message<paren_close> = "expected `)`";
template <> inline constexpr const char* error_message<list_close> = "expected `,` or `]` in the list";
template <> inline constexpr const char* error_message<index_close> = "expected `]` after the index";
template <> inline constexpr const char* error_message<call_close> = "expected `,` or `)` in the argument list";
template <> inline constexpr const char* error_message<reduce_colon> = "expected `:` before the reduction's body";
template <> inline constexpr const char* error_message<kw_then> = "expected `then`";
template <> inline constexpr const char* error_message<kw_else> = "expected `else` (an `if` expression needs both branches)";
template <> inline constexpr const char* error_message<kw_in> = "expected `in`";
template <> inline constexpr const char* error_message<kw_up_to> = "expected `up to` and the most rounds of the `iterate`";
template <> inline constexpr const char* error_message<iterate_close> = "expected `}` after the body of the `iterate`";
template <> inline constexpr const char* error_message<match_open> = "expected `{` after the value to match";
template <> inline constexpr const char* error_message<match_close> = "expected `,` or `}` after a match arm";
template <> inline constexpr const char* error_message<arm_arrow> = "expected `=>` after the pattern";
template <> inline constexpr const char* error_message<pattern> = "expected a pattern";
template <> inline constexpr const char* error_message<import_target> =
    "expected a file name in quotes or a standard module such as `std.psrb`";
template <> inline constexpr const char* error_message<short_code> =
    "expected the behaviour's short code, a string such as \"REM\"";
template <> inline constexpr const char* error_message<rule_id> = "expected the rule's id, an integer";
template <> inline constexpr const char* error_message<rule_text> = "expected the rule's text, a string";
template <> inline constexpr const char* error_message<rule_effect> =
    "expected `forbid …;` or `require …;` (after at most one `when …;`)";
template <> inline constexpr const char* error_message<rule_names> = "expected the names of behaviours";
template <> inline constexpr const char* error_message<feature_kind> =
    "expected a feature kind: categorical, numeric or ignored";
template <> inline constexpr const char* error_message<agent_id> = "expected the agent's id, a string";
template <> inline constexpr const char* error_message<policy_path> = "expected the policy's file name, a string";
template <> inline constexpr const char* error_message<handler_event> = "expected `step` or a behaviour after `on`";
template <> inline constexpr const char* error_message<entry_colon> = "expected `:` and the entry's pattern";
template <> inline constexpr const char* error_message<entry_pattern> =
    "expected the entry's pattern, a string such as \"2 REM; 3 SNZ\"";
template <> inline constexpr const char* error_message<integer_lit> = "expected an integer";
template <> inline constexpr const char* error_message<allow_code> = "expected the code of a lint finding, such as L001";
template <> inline constexpr const char* error_message<allow_kind> =
    "expected what the finding is about: rule, behaviour, knowledge or character";
template <> inline constexpr const char* error_message<allow_target> = "expected the rule's id or the declaration's name";
template <> inline constexpr const char* error_message<file_end> =
    "expected a declaration (import, enum, record, input, const, def, fn, behaviour, value, rule, traits, "
    "character, knowledge, explanations, governor, world, scenario, catalogue, table or allow)";

struct errors {
    // Messages only replace the text of must<> failures; no rule raises on its own.
    template <typename Rule>
    static constexpr bool raise_on_failure = false;
    template <typename Rule>
    static constexpr const char* message = error_message<Rule>;
};

template <typename Rule>
using control = pegtl::must_if<errors, pegtl::normal, true>::control<Rule>;

}  // namespace ethos::grammar
