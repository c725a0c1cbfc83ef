// Designer replies (SPEC §6): a NAME: and a DESCRIPTION: line, then either SEARCH/REPLACE
// blocks against the parent design YAML or one full ```yaml block. Parsing refuses what
// is not an edit of the design file; applying names the block that failed, so the error
// text can go straight into the validation retry prompt.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/core/check.h"

namespace lemca::llm {

// A reply that cannot be used; the message is written for the LLM's retry as much as for
// people ("block 2: SEARCH text not found in the design (first line: `...`)").
class ReplyError : public Error {
 public:
  using Error::Error;
};

constexpr size_t kMaxReplyBytes = 256 * 1024;

struct SearchReplaceBlock {
  std::string search;  // lines between the markers, joined by '\n' (no final newline)
  std::string replace;
  int line = 0;  // reply line of the SEARCH marker (1-based)
};

struct ParsedReply {
  std::string name;         // from NAME: ("" when absent)
  std::string description;  // from DESCRIPTION: ("" when absent)
  std::vector<SearchReplaceBlock> blocks;
  std::optional<std::string> full_yaml;  // set when the reply is one ```yaml block
  std::vector<std::string> notes;        // things ignored on the way, for the proposal record
};

// Splits a reply into its parts. Throws ReplyError when the reply is too large, not text,
// has no block at all, a malformed or truncated block, a block naming another file, a
// shell-command block, or several full YAML blocks.
ParsedReply ParseReply(const std::string& reply);

// Applies blocks in order (each sees the previous edits). Per block: an exact match of the
// SEARCH text first; else a whitespace-tolerant line match (indentation may differ by one
// constant amount over the block, trailing blanks and runs of inner blanks are ignored,
// blank lines around SEARCH are ignored; REPLACE is re-indented by the same amount).
// Zero or several matches throw ReplyError naming the block and SEARCH's first line.
// `notes` (optional) receives one line per block matched tolerantly.
std::string ApplySearchReplace(const std::string& parent,
                               const std::vector<SearchReplaceBlock>& blocks,
                               std::vector<std::string>* notes = nullptr);

struct ProposalResult {
  std::string new_yaml;     // the child design text (ends with a newline)
  std::string name;         // NAME:, else the YAML's top-level name
  std::string description;  // DESCRIPTION:, else the YAML's top-level rationale
  int blocks_applied = 0;   // 0 for a full-YAML reply
  bool full_rewrite = false;
  std::vector<std::string> notes;
};

// ParseReply + ApplySearchReplace (or take the full YAML). A result identical to the parent
// is a ReplyError too: it would only re-evaluate the parent. Schema checks are the caller's
// (the design validator).
ProposalResult ApplyReply(const std::string& parent_yaml, const std::string& reply);

// The text of a compaction reply (the new design log): think blocks dropped, one wrapping
// ```markdown fence removed, trimmed. Throws ReplyError when empty, too large or not text.
std::string ParseDesignLog(const std::string& reply);

// `reply` without <think>...</think> / <thinking>...</thinking> sections (an unclosed one
// runs to the end) and with newlines normalised to "\n".
std::string StripReasoning(const std::string& reply);

}  // namespace lemca::llm
