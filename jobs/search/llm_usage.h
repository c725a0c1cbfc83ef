// LLM usage of a run. Every call the LLM designer makes is appended to its generation's
// ledger, gen_<g>/llm_calls.jsonl (one JSON line per call, never rewritten), so a stage that
// is rerun (its proposal/ folder cleared, its summary/usage.json overwritten) still counts
// what its earlier attempts spent. The usage.json files beside the calls (one per proposal,
// gen_<g>/designs/<id>/proposal/usage.json, and one per design-log compaction,
// gen_<g>/summary/usage.json) describe the latest attempt; a generation without a ledger
// (made by older code) is summed from them. The totals are written as gen_<g>/usage.json and
// the run's usage.json, and they seed the usage meter of every process that joins the run
// later, so the run's hard budget cap counts what earlier processes and attempts spent.
#pragma once

#include <filesystem>
#include <string>

#include "engine/llm/usage_meter.h"
#include "jobs/tree.h"

namespace lemca::jobs {

// The totals of one usage.json ({calls, prompt_tokens, completion_tokens, total_tokens,
// usd}); throws lemca::Error naming the file when it is not such an object.
llm::UsageTotals ReadUsage(const fs::path& usage_json);

// The usage.json text of `totals` (2-space JSON, the fields above).
std::string UsageJson(const llm::UsageTotals& totals);

// gen_<g>/llm_calls.jsonl.
fs::path CallLedger(const RunTree& tree, int generation);

// Appends one call's usage to the ledger of `generation`, labelled `where` (e.g.
// "designs/g001_o0/proposal"). The first line of a new ledger carries what the generation's
// usage.json files already held (calls made by older code). Throws lemca::Error naming the
// file when it cannot be written.
void AppendCallUsage(const RunTree& tree, int generation, const std::string& where,
                     const llm::UsageTotals& call);

// Generation g's usage: its ledger's sum, or without a ledger the sum over its proposal/ and
// summary/ usage.json files; `files` gets how many files were read.
llm::UsageTotals GenerationUsage(const RunTree& tree, int generation, int* files = nullptr);

// The sum over every generation folder of the run (recomputed from the ledgers and per-call
// files, not from the written totals); `files` gets how many files were summed.
llm::UsageTotals RunUsage(const RunTree& tree, int* files = nullptr);

// Writes gen_<g>/usage.json for generation g and the run's usage.json (every generation),
// when some usage.json exists or `always`. A file whose text would not change is left
// untouched (a rerun of a finished generation writes nothing).
void WriteUsageTotals(const RunTree& tree, int generation, bool always = false);

// "1234 tokens in 5 calls" (+ ", 0.0123 USD" when priced).
std::string DescribeUsage(const llm::UsageTotals& totals);

}  // namespace lemca::jobs
