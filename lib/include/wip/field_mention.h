// Messages that name other fields (STYLE.md practice 4): a library message refers to an option the
// caller can set by its field ("allowed surface flat or incline"), and each face spells the field
// its own way (the CLI's --surface, a Python keyword).
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "wip/error.h"

namespace wip {

// A field named inside a message as something the caller can set.
std::string FieldMention(std::string_view field);

// wip::invalid_argument whose message names other fields (FieldMention): what() spells each as the
// field, Spelled as a face's spelling.
class invalid_choice : public invalid_argument {
 public:
  invalid_choice(std::string field, const std::string& marked_message);
  std::string Spelled(const std::function<std::string(const std::string&)>& spell) const;

 private:
  std::string marked_;
};

// The message of `error` with the fields it names spelled by `spell` (what() for one naming none).
std::string SpelledMessage(const invalid_argument& error,
                           const std::function<std::string(const std::string&)>& spell);
// The message of `error` with its mentions kept, to carry it elsewhere (an MPI rank's refusal to
// every rank) and throw it again as an invalid_choice.
std::string MarkedMessage(const invalid_argument& error);

}  // namespace wip
