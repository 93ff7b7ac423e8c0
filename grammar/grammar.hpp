// The PEGTL grammar of the ethos policy language (docs/language.md §2).
//
// House style (after taocpp/config): one rule per line, rules kept apart from any action.
// Layout: a rule never starts or ends with whitespace; composite rules put `ws` between their
// tokens, so every parse-tree node's range covers exactly its own text. Every `must` point has an
// error_message (checked at compile time by must_if<…, true>), and nesting is bounded by `nest<>`.
#pragma once

#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze_traits.hpp>

namespace ethos::grammar {

namespace pegtl = tao::pegtl;
using pegtl::alnum;
using pegtl::alpha;
using pegtl::at;
using pegtl::digit;
using pegtl::eof;
using pegtl::if_must;
using pegtl::must;
using pegtl::not_at;
using pegtl::not_one;
using pegtl::one;
using pegtl::opt;
using pegtl::plus;
using pegtl::seq;
using pegtl::sor;
using pegtl::star;
using pegtl::two;

inline constexpr std::size_t max_nesting = 96;
inline constexpr std::size_t max_identifier = 128;
// Long flat chains (`a + b + …`, `x.f.g…`) build tall trees without syntactic nesting; every later
// pass recurses over the tree, so its height is bounded too.
inline constexpr std::uint32_t max_expression_height = 400;

// Bounds recursion: `R` may nest at most max_nesting levels deep, so a file of a million `(` is a
// positioned error instead of a stack overflow.
template <typename R>
struct nest {
    using rule_t = nest;
    using subs_t = pegtl::type_list<R>;

    template <pegtl::apply_mode A, pegtl::rewind_mode M, template <typename...> class Action,
              template <typename...> class Control, typename ParseInput, typename... States>
    [[nodiscard]] static bool match(ParseInput& in, States&&... st) {
        struct guard {
            std::size_t& depth;
            explicit guard(std::size_t& d) : depth(++d) {}
            ~guard() { --depth; }
            guard(const guard&) = delete;
            guard& operator=(const guard&) = delete;
        } g(in.private_depth);
        if (in.private_depth > max_nesting + 1)  // the outermost level is not nesting
            throw pegtl::parse_error("nesting is deeper than 96 levels", in);
        return Control<R>::template match<A, M, Action, Control>(in, st...);
    }
};

// ---------------------------------------------------------------- lexical

struct bom : pegtl::utf8::bom {};
struct comment : seq<two<'/'>, star<not_one<'\n', '\r'>>> {};
// Whitespace is the four characters docs/language.md lists; a form feed or a vertical tab is an
// error where it stands, not a silent space.
struct ws : star<sor<one<' ', '\t', '\n', '\r'>, comment>> {};

struct ident_first : sor<alpha, one<'_'>> {};
struct ident_other : sor<alnum, one<'_'>> {};

struct kw_and : TAO_PEGTL_KEYWORD("and") {};
struct kw_or : TAO_PEGTL_KEYWORD("or") {};
struct kw_not : TAO_PEGTL_KEYWORD("not") {};
struct kw_if : TAO_PEGTL_KEYWORD("if") {};
struct kw_then : TAO_PEGTL_KEYWORD("then") {};
struct kw_else : TAO_PEGTL_KEYWORD("else") {};
struct kw_let : TAO_PEGTL_KEYWORD("let") {};
struct kw_in : TAO_PEGTL_KEYWORD("in") {};
struct kw_match : TAO_PEGTL_KEYWORD("match") {};
struct kw_true : TAO_PEGTL_KEYWORD("true") {};
struct kw_false : TAO_PEGTL_KEYWORD("false") {};
struct kw_none : TAO_PEGTL_KEYWORD("none") {};
struct kw_for : TAO_PEGTL_KEYWORD("for") {};
struct kw_propose : TAO_PEGTL_KEYWORD("propose") {};
struct kw_iterate : TAO_PEGTL_KEYWORD("iterate") {};
struct reserved : sor<kw_and, kw_or, kw_not, kw_if, kw_then, kw_else, kw_let, kw_in, kw_match, kw_true, kw_false,
                      kw_none, kw_for, kw_propose, kw_iterate> {};

// Words that open declarations and items; not reserved, so `value` or `steps` stay usable as names.
struct kw_import : TAO_PEGTL_KEYWORD("import") {};
struct kw_as : TAO_PEGTL_KEYWORD("as") {};
struct kw_enum : TAO_PEGTL_KEYWORD("enum") {};
struct kw_record : TAO_PEGTL_KEYWORD("record") {};
struct kw_input : TAO_PEGTL_KEYWORD("input") {};
struct kw_const : TAO_PEGTL_KEYWORD("const") {};
struct kw_def : TAO_PEGTL_KEYWORD("def") {};
struct kw_fn : TAO_PEGTL_KEYWORD("fn") {};
struct kw_behaviour : TAO_PEGTL_KEYWORD("behaviour") {};
struct kw_value : TAO_PEGTL_KEYWORD("value") {};
struct kw_rule : TAO_PEGTL_KEYWORD("rule") {};
struct kw_when : TAO_PEGTL_KEYWORD("when") {};
struct kw_forbid : TAO_PEGTL_KEYWORD("forbid") {};
struct kw_require : TAO_PEGTL_KEYWORD("require") {};
struct kw_traits : TAO_PEGTL_KEYWORD("traits") {};
struct kw_character : TAO_PEGTL_KEYWORD("character") {};
struct kw_knowledge : TAO_PEGTL_KEYWORD("knowledge") {};
struct kw_feature : TAO_PEGTL_KEYWORD("feature") {};
struct kw_column : TAO_PEGTL_KEYWORD("column") {};
struct kw_explanations : TAO_PEGTL_KEYWORD("explanations") {};
struct kw_governor : TAO_PEGTL_KEYWORD("governor") {};
struct kw_world : TAO_PEGTL_KEYWORD("world") {};
struct kw_param : TAO_PEGTL_KEYWORD("param") {};
struct kw_steps : TAO_PEGTL_KEYWORD("steps") {};
struct kw_seed : TAO_PEGTL_KEYWORD("seed") {};
struct kw_agent : TAO_PEGTL_KEYWORD("agent") {};
struct kw_sink : TAO_PEGTL_KEYWORD("sink") {};
struct kw_receives : TAO_PEGTL_KEYWORD("receives") {};
struct kw_var : TAO_PEGTL_KEYWORD("var") {};
struct kw_on : TAO_PEGTL_KEYWORD("on") {};
struct kw_scenario : TAO_PEGTL_KEYWORD("scenario") {};
struct kw_policy : TAO_PEGTL_KEYWORD("policy") {};
struct kw_set : TAO_PEGTL_KEYWORD("set") {};
struct kw_expect : TAO_PEGTL_KEYWORD("expect") {};
struct kw_catalogue : TAO_PEGTL_KEYWORD("catalogue") {};
struct kw_table : TAO_PEGTL_KEYWORD("table") {};
struct kw_allow : TAO_PEGTL_KEYWORD("allow") {};
struct kw_where : TAO_PEGTL_KEYWORD("where") {};
struct kw_end : TAO_PEGTL_KEYWORD("end") {};
struct kw_number : TAO_PEGTL_KEYWORD("number") {};
struct kw_int : TAO_PEGTL_KEYWORD("int") {};
struct kw_bool : TAO_PEGTL_KEYWORD("bool") {};
struct kw_string : TAO_PEGTL_KEYWORD("string") {};
struct kw_dist : TAO_PEGTL_KEYWORD("dist") {};
struct kw_bin : TAO_PEGTL_KEYWORD("bin") {};
struct kw_behaviour_type : TAO_PEGTL_KEYWORD("behaviour") {};
struct kw_list : TAO_PEGTL_KEYWORD("list") {};

struct identifier : seq<not_at<reserved>, ident_first, star<ident_other>> {};
struct name : identifier {};  // an identifier in a must<> position ("expected a name")

// Punctuation, each its own rule so that a missing one gets its own message.
struct semi : one<';'> {};
struct colon : one<':'> {};
struct comma : one<','> {};
struct lbrace : one<'{'> {};
struct rbrace : one<'}'> {};
struct lparen : one<'('> {};
struct rparen : one<')'> {};
struct lbracket : one<'['> {};
struct rbracket : one<']'> {};
struct equals : seq<one<'='>, not_at<one<'=', '>'>>> {};
struct arrow : seq<one<'-'>, one<'>'>> {};
struct fat_arrow : seq<one<'='>, one<'>'>> {};
struct dot : one<'.'> {};
struct langle : one<'<'> {};
struct rangle : one<'>'> {};

// ---------------------------------------------------------------- literals

struct exponent_digits : plus<digit> {};
struct exponent : seq<one<'e', 'E'>, opt<one<'+', '-'>>, must<exponent_digits>> {};
struct fraction : seq<one<'.'>, plus<digit>> {};
// A number never runs into a name: `0x10` or `5kg` is an error at the letter, not a puzzling
// "expected an expression" at the `0`.
struct number_end : not_at<ident_other> {};
struct number_lit : seq<plus<digit>, sor<seq<fraction, opt<exponent>>, exponent>, must<number_end>> {};
struct integer_lit : seq<plus<digit>, must<number_end>> {};
struct numeric_lit : sor<number_lit, integer_lit> {};

struct expr;
struct str_close : one<'"'> {};
struct str_escape_char : one<'"', '\\', 'n', 't', '{', '}'> {};
struct str_escape : seq<one<'\\'>, must<str_escape_char>> {};
struct str_interp_close : one<'}'> {};
struct str_interp : if_must<one<'{'>, ws, expr, ws, str_interp_close> {};
struct str_text : plus<not_one<'"', '\\', '{', '}', '\n', '\r'>> {};
struct string_lit : if_must<one<'"'>, star<sor<str_text, str_escape, str_interp>>, str_close> {};

struct kw_bools : sor<kw_true, kw_false> {};
struct literal : sor<numeric_lit, string_lit, kw_bools, kw_none> {};

// ---------------------------------------------------------------- types

struct type;
struct range_close : rbracket {};
struct type_range : if_must<kw_in, ws, lbracket, ws, expr, ws, comma, ws, expr, ws, range_close> {};
struct type_list_close : rangle {};
struct type_list : if_must<kw_list, ws, langle, ws, type, ws, type_list_close> {};
struct type_scalar : sor<kw_number, kw_int> {};
struct type_ranged : seq<type_scalar, opt<ws, type_range>> {};
struct type_simple : sor<kw_bool, kw_string, kw_dist, kw_bin, kw_behaviour_type> {};
struct type_named : identifier {};
struct type_optional : seq<one<'?'>, not_at<one<'?'>>> {};
struct type_base : sor<type_list, type_ranged, type_simple, type_named> {};
struct type : nest<seq<type_base, opt<ws, type_optional>>> {};

// ---------------------------------------------------------------- expressions

struct op_coalesce : two<'?'> {};
struct op_cmp : sor<TAO_PEGTL_STRING("=="), TAO_PEGTL_STRING("!="), TAO_PEGTL_STRING("<="), TAO_PEGTL_STRING(">="),
                    seq<one<'<'>, not_at<one<'='>>>, seq<one<'>'>, not_at<one<'='>>>> {};
struct op_add : seq<one<'+', '-'>, not_at<one<'=', '>'>>> {};
struct op_mul : seq<one<'*', '/', '%'>, not_at<one<'/', '='>>> {};
struct op_neg : seq<one<'-'>, not_at<one<'=', '>'>>> {};
struct op_not : kw_not {};

struct paren_close : rparen {};
struct paren_expr : if_must<lparen, ws, expr, ws, paren_close> {};
struct list_close : rbracket {};
struct list_items : seq<expr, star<ws, comma, ws, expr>, opt<ws, comma>> {};
struct list_lit : if_must<lbracket, ws, opt<list_items>, ws, list_close> {};

struct pattern_path : seq<identifier, star<ws, dot, ws, must<name>>> {};
struct pattern_neg : seq<op_neg, ws, numeric_lit> {};
struct pattern : sor<literal, pattern_neg, pattern_path> {};
struct pattern_alt : seq<one<'|'>, not_at<one<'|'>>> {};
struct arm_patterns : seq<pattern, star<ws, pattern_alt, ws, must<pattern>>> {};
struct arm_arrow : fat_arrow {};
struct match_arm : if_must<arm_patterns, ws, arm_arrow, ws, expr> {};
struct match_close : rbrace {};
struct match_arms : seq<match_arm, star<ws, comma, ws, match_arm>, opt<ws, comma>> {};
struct match_open : lbrace {};
struct match_expr : if_must<kw_match, ws, expr, ws, match_open, ws, opt<match_arms>, ws, match_close> {};

struct primary : sor<literal, match_expr, identifier, paren_expr, list_lit> {};

struct reduce_where : if_must<kw_where, ws, expr> {};
struct reduce_colon : colon {};
struct reduce_args : seq<identifier, ws, kw_in, ws, must<expr>, ws, opt<reduce_where, ws>, must<reduce_colon>, ws, must<expr>> {};
struct arg_label : seq<identifier, ws, colon, not_at<one<':'>>> {};
struct call_arg : seq<opt<arg_label, ws>, expr> {};
struct call_args : seq<call_arg, star<ws, comma, ws, call_arg>, opt<ws, comma>> {};
struct call_close : rparen {};
struct call_suffix : if_must<lparen, ws, opt<sor<reduce_args, call_args>>, ws, call_close> {};
struct index_close : rbracket {};
struct index_suffix : if_must<lbracket, ws, expr, ws, index_close> {};
struct field_suffix : if_must<dot, ws, name> {};
struct postfix : seq<primary, star<ws, sor<field_suffix, call_suffix, index_suffix>>> {};

struct unary;
struct neg_expr : if_must<op_neg, ws, nest<unary>> {};
struct unary : sor<neg_expr, postfix> {};
struct product : seq<unary, star<ws, op_mul, ws, must<unary>>> {};
struct sum : seq<product, star<ws, op_add, ws, must<product>>> {};
struct compare : seq<sum, opt<ws, op_cmp, ws, must<sum>>> {};
struct not_expr;
struct not_apply : if_must<op_not, ws, nest<not_expr>> {};
struct not_expr : sor<not_apply, compare> {};
struct and_expr : seq<not_expr, star<ws, kw_and, ws, must<not_expr>>> {};
struct or_expr : seq<and_expr, star<ws, kw_or, ws, must<and_expr>>> {};
struct coalesce : seq<or_expr, star<ws, op_coalesce, ws, must<or_expr>>> {};
struct if_expr : if_must<kw_if, ws, expr, ws, kw_then, ws, expr, ws, kw_else, ws, expr> {};
struct let_expr : if_must<kw_let, ws, name, ws, equals, ws, expr, ws, kw_in, ws, expr> {};
// `iterate x = init up to n { body }`: `up` and `to` are not reserved (`to:` labels a discretise).
struct kw_up_to : seq<TAO_PEGTL_KEYWORD("up"), ws, TAO_PEGTL_KEYWORD("to")> {};
struct iterate_close : rbrace {};
struct iterate_expr : if_must<kw_iterate, ws, name, ws, equals, ws, expr, ws, kw_up_to, ws, expr, ws, lbrace, ws, expr, ws, iterate_close> {};
struct expr : nest<sor<if_expr, let_expr, iterate_expr, coalesce>> {};

// ---------------------------------------------------------------- statements

struct stmt;
struct block_close : rbrace {};
struct block : if_must<lbrace, ws, star<stmt, ws>, block_close> {};
struct block_open : lbrace {};
struct let_stmt : if_must<kw_let, ws, name, ws, opt<colon, ws, type, ws>, equals, ws, expr, ws, semi> {};
struct assign_op : sor<equals, TAO_PEGTL_STRING("+="), TAO_PEGTL_STRING("-=")> {};
// `a.b[i].c`: a variable, then fields and list elements (`[` … `]` is `place_index`).
struct place_index : seq<lbracket, ws, expr, ws, rbracket> {};
struct place : seq<identifier, star<ws, sor<seq<dot, ws, must<name>>, place_index>>> {};
struct assign_stmt : seq<place, ws, assign_op, ws, must<expr>, ws, must<semi>> {};
struct if_open : at<lbrace> {};
struct else_if : if_must<kw_if, ws, expr, ws, if_open, nest<block>> {};
struct else_body : sor<else_if, seq<if_open, nest<block>>> {};
struct else_branch : if_must<kw_else, ws, else_body> {};
struct if_stmt : if_must<kw_if, ws, expr, ws, if_open, nest<block>, star<ws, else_branch>> {};
struct for_stmt : if_must<kw_for, ws, name, ws, kw_in, ws, expr, ws, if_open, nest<block>> {};
struct propose_stmt : if_must<kw_propose, ws, expr, ws, semi> {};
struct expr_stmt : if_must<expr, ws, semi> {};
// `end "reason";`: `end` stays a name elsewhere (`end = 3;`, `end(x);`), so the string decides.
struct end_stmt : seq<kw_end, ws, string_lit, ws, must<semi>> {};
struct stmt : sor<let_stmt, if_stmt, for_stmt, propose_stmt, end_stmt, assign_stmt, expr_stmt> {};

// ---------------------------------------------------------------- declarations

struct doc_string : string_lit {};
struct decl_end : semi {};
struct body_open : lbrace {};
struct body_close : rbrace {};

struct dotted : seq<identifier, star<ws, dot, ws, must<name>>> {};
struct import_target : sor<string_lit, dotted> {};
struct import_alias : if_must<kw_as, ws, name> {};
struct import_decl : if_must<kw_import, ws, import_target, ws, opt<import_alias, ws>, decl_end> {};

struct member_code : if_must<equals, ws, integer_lit> {};
struct enum_member : seq<identifier, opt<ws, member_code>, opt<ws, doc_string>> {};
struct enum_members : seq<enum_member, star<ws, comma, ws, enum_member>, opt<ws, comma>> {};
struct enum_decl : if_must<kw_enum, ws, name, ws, body_open, ws, opt<enum_members>, ws, body_close> {};

struct field_decl : if_must<identifier, ws, colon, ws, type> {};
struct record_fields : seq<field_decl, star<ws, comma, ws, field_decl>, opt<ws, comma>> {};
struct record_decl : if_must<kw_record, ws, name, ws, body_open, ws, opt<record_fields>, ws, body_close> {};

struct type_annotation : if_must<colon, ws, type> {};
struct input_decl : if_must<kw_input, ws, name, ws, colon, ws, type, ws, opt<doc_string, ws>, decl_end> {};
struct const_decl : if_must<kw_const, ws, name, ws, opt<type_annotation, ws>, equals, ws, expr, ws, decl_end> {};
struct def_decl : if_must<kw_def, ws, name, ws, opt<type_annotation, ws>, equals, ws, expr, ws, decl_end> {};
struct fn_param : if_must<identifier, ws, colon, ws, type> {};
struct fn_params : seq<fn_param, star<ws, comma, ws, fn_param>, opt<ws, comma>> {};
struct fn_return : if_must<arrow, ws, type> {};
struct fn_decl : if_must<kw_fn, ws, name, ws, lparen, ws, opt<fn_params>, ws, paren_close, ws, opt<fn_return, ws>, equals,
                         ws, expr, ws, decl_end> {};

struct short_code : string_lit {};
struct behaviour_decl : if_must<kw_behaviour, ws, name, ws, short_code, ws, opt<doc_string, ws>, decl_end> {};

struct property : if_must<seq<identifier, ws, colon>, ws, expr, ws, semi> {};
// `value v for p in people { … }`: a per-person value, one utility per element of the list.
struct value_for : if_must<kw_for, ws, name, ws, kw_in, ws, expr> {};
struct value_decl : if_must<kw_value, ws, name, ws, opt<value_for, ws>, body_open, ws, star<property, ws>, body_close> {};

struct rule_id : integer_lit {};
struct rule_text : string_lit {};
struct rule_when : if_must<kw_when, ws, expr, ws, semi> {};
struct rule_names : seq<name, star<ws, comma, ws, must<name>>> {};
struct rule_mode : sor<kw_forbid, kw_require> {};
struct rule_effect : if_must<rule_mode, ws, rule_names, ws, semi> {};
struct rule_decl : if_must<kw_rule, ws, rule_id, ws, rule_text, ws, body_open, ws, opt<rule_when, ws>, rule_effect, ws,
                           body_close> {};

// A range after a named type (`Control in [0, 2]`) is read so that the checker can refuse it on
// an enum trait with its own error (E0700), rather than the parser's "expected `;`".
struct trait_item : if_must<identifier, ws, colon, ws, type, ws, opt<type_range, ws>, opt<doc_string, ws>, semi> {};
struct traits_decl : if_must<kw_traits, ws, body_open, ws, star<trait_item, ws>, body_close> {};
struct character_decl : if_must<kw_character, ws, name, ws, opt<doc_string, ws>, body_open, ws, star<property, ws>,
                                body_close> {};

struct feature_kind : identifier {};
struct transform_args : seq<call_arg, star<ws, comma, ws, call_arg>, opt<ws, comma>> {};
struct transform_call : if_must<lparen, ws, opt<transform_args>, ws, call_close> {};
struct feature_transform : seq<not_at<kw_column>, identifier, opt<ws, transform_call>> {};
struct feature_column : string_lit {};   // the case-file column, when it is not the feature's name
struct feature_decl : if_must<kw_feature, ws, name, ws, colon, ws, feature_kind, ws, opt<feature_transform, ws>,
                              opt<kw_column, ws, feature_column, ws>, equals, ws,
                              expr, ws, semi> {};
struct knowledge_item : sor<feature_decl, property> {};
struct knowledge_decl : if_must<kw_knowledge, ws, name, ws, body_open, ws, star<knowledge_item, ws>, body_close> {};
struct explanations_for : if_must<kw_for, ws, name> {};   // the evaluator whose outcomes it names
struct explanations_decl : if_must<kw_explanations, ws, name, ws, opt<explanations_for, ws>, body_open, ws, star<property, ws>, body_close> {};
struct governor_decl : if_must<kw_governor, ws, name, ws, body_open, ws, star<property, ws>, body_close> {};

struct param_decl : if_must<kw_param, ws, name, ws, colon, ws, type, ws, equals, ws, expr, ws, semi> {};
struct steps_item : if_must<kw_steps, ws, expr, ws, semi> {};
struct agent_id : string_lit {};
struct receives : if_must<kw_receives, ws, type> {};
struct var_decl : if_must<kw_var, ws, name, ws, colon, ws, type, ws, equals, ws, expr, ws, semi> {};
struct handler_event : name {};
struct handler : if_must<kw_on, ws, handler_event, ws, if_open, nest<block>> {};
struct agent_item : sor<var_decl, handler> {};
struct agent_decl : if_must<kw_agent, ws, name, ws, agent_id, ws, opt<receives, ws>, body_open, ws, star<agent_item, ws>,
                            body_close> {};
struct sink_decl : if_must<kw_sink, ws, name, ws, agent_id, ws, opt<receives, ws>, semi> {};
struct world_item : sor<param_decl, steps_item, agent_decl, sink_decl> {};
struct world_decl : if_must<kw_world, ws, name, ws, body_open, ws, star<world_item, ws>, body_close> {};

struct policy_path : string_lit {};
struct scen_world : if_must<kw_world, ws, name, ws, semi> {};
struct scen_policy : if_must<kw_policy, ws, policy_path, ws, semi> {};
struct scen_character : if_must<kw_character, ws, name, ws, semi> {};
struct scen_set : if_must<kw_set, ws, name, ws, equals, ws, expr, ws, semi> {};
struct scen_steps : if_must<kw_steps, ws, expr, ws, semi> {};
struct scen_expect : if_must<kw_expect, ws, expr, ws, semi> {};
struct scen_seed : if_must<kw_seed, ws, expr, ws, semi> {};   // the seed of the run's random draws
struct scenario_item : sor<scen_world, scen_policy, scen_character, scen_set, scen_steps, scen_expect, scen_seed> {};
struct scenario_decl : if_must<kw_scenario, ws, name, ws, opt<doc_string, ws>, body_open, ws, star<scenario_item, ws>,
                               body_close> {};

// A catalogue of named behaviours: `1 "doc": "2 REM; 3 SNZ {…} ...";`. The pattern is a string
// without interpolation, so braces are plain text in it; the checker parses what it says.
struct entry_id : seq<opt<one<'-'>>, plus<digit>, not_at<ident_other>> {};
struct entry_colon : colon {};
struct pattern_text : plus<not_one<'"', '\\', '\n', '\r'>> {};
struct pattern_lit : if_must<one<'"'>, star<sor<pattern_text, str_escape>>, str_close> {};
struct entry_pattern : pattern_lit {};
struct catalogue_entry : if_must<entry_id, ws, opt<doc_string, ws>, entry_colon, ws, entry_pattern, ws, semi> {};
struct catalogue_decl : if_must<kw_catalogue, ws, name, ws, opt<doc_string, ws>, body_open, ws, star<catalogue_entry, ws>,
                                body_close> {};
struct table_decl : if_must<kw_table, ws, name, ws, opt<doc_string, ws>, body_open, ws, star<property, ws>, body_close> {};

// A lint finding accepted where a facility has reviewed it: `allow L001 rule 2 "why";`. The code,
// what it is about (a word and a rule id or name) and the reason; the checker checks all three.
struct allow_code : identifier {};
struct allow_kind : identifier {};
struct allow_target : sor<integer_lit, identifier> {};
struct allow_reason : string_lit {};
struct allow_decl : if_must<kw_allow, ws, allow_code, ws, allow_kind, ws, allow_target, ws, opt<allow_reason, ws>, decl_end> {};

struct declaration : sor<import_decl, enum_decl, record_decl, input_decl, const_decl, def_decl, fn_decl, behaviour_decl,
                         value_decl, rule_decl, traits_decl, character_decl, knowledge_decl, explanations_decl,
                         governor_decl, world_decl, scenario_decl, catalogue_decl, table_decl, allow_decl> {};
struct file_end : eof {};
struct file : seq<opt<bom>, ws, star<declaration, ws>, must<file_end>> {};

}  // namespace ethos::grammar

namespace tao::pegtl {
template <typename Name, typename R>
struct analyze_traits<Name, ethos::grammar::nest<R>> : analyze_traits<Name, typename R::rule_t> {};
}  // namespace tao::pegtl
