// Messages that name other fields (STYLE.md practice 4): a library message refers to an option the
// caller can set by its field ("allowed surface = flat or incline"), or to another analysis
// ("uneven"), and each face spells the mention its own way: the CLI's "--surface flat or incline"
// and "wip uneven", Python's "surface='flat' or 'incline'" and a call of the module.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "wip/error.h"

namespace wip {

// A field named inside a message as something the caller can set: alone ("a larger step"), or set to
// one of `names` (FieldMention("surface", {"flat", "incline"})), each a word the caller types (a
// face that quotes strings quotes each), or to a number written `number` ("from2 = X2": unquoted).
std::string FieldMention(std::string_view field);
std::string FieldMention(std::string_view field, std::initializer_list<std::string_view> names);
std::string NumberMention(std::string_view field, std::string_view number);
// Another analysis named inside a message (its CLI subcommand: "uneven", "cycle", "simulate").
std::string AnalysisMention(std::string_view analysis);
// Field mentions given together, as one call's options: a face joins them its own way (the CLI's
// "--surface curve --curve SPEC", Python's "surface='curve', curve='SPEC'").
std::string Together(std::initializer_list<std::string> mentions);

// One mention, as a face reads it to spell it.
struct Mention {
  enum class Kind { kField, kAnalysis, kJoin };  // kJoin: between two mentions given Together
  Kind kind = Kind::kField;
  std::string name;                 // the library's field (surface, from2) or the subcommand (uneven)
  std::vector<std::string> values;  // what the field is set to, alternatives in order; none: alone
  bool numeric = false;             // the values are numbers (unquoted), not names
};
using Spelling = std::function<std::string(const Mention&)>;

// The three dialects of a field mention, its field spelled `name` by the face: the library's own
// ("surface = flat or incline", what() of an invalid_choice), a flag and its values ("--surface flat
// or incline"), a keyword assigned a value ("surface='flat' or 'incline'", "from2=X2").
std::string AsFieldText(const std::string& name, const Mention& m);
std::string AsFlagText(const std::string& name, const Mention& m);
std::string AsKeywordText(const std::string& name, const Mention& m);

// wip::invalid_argument whose message names other fields (FieldMention): what() spells each in the
// library's own dialect (AsFieldText, an analysis by its name), Spelled as a face's spelling.
class invalid_choice : public invalid_argument {
 public:
  invalid_choice(std::string field, const std::string& marked_message);
  std::string Spelled(const Spelling& spell) const;

 private:
  std::string marked_;
};

// The message of `error` with the mentions it holds spelled by `spell` (what() for one naming none).
std::string SpelledMessage(const invalid_argument& error, const Spelling& spell);
// The message of `error` with its mentions kept, to carry it elsewhere (an MPI rank's refusal to
// every rank) and throw it again as an invalid_choice.
std::string MarkedMessage(const invalid_argument& error);

// A text kept with its mentions (a Summary's explanation, as ExactBasinSummary::message) spelled by
// `spell`; PlainText spells them as what() does. Text without mentions is returned as it is.
std::string SpelledText(const std::string& marked, const Spelling& spell);
std::string PlainText(const std::string& marked);

}  // namespace wip
