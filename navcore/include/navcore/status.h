// navcore/status.h: the one error channel of the library.
//
// Every fallible call returns a Status (or a result struct holding one). The
// core never prints, never exits and never throws across its API for bad
// data: it says what is wrong in `message`, naming the offending item
// (obstacle index or id, file line).
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace navcore {

/// What happened. Path-query outcomes use the contract's names (§4).
enum class StatusCode : std::uint8_t {
  ok = 0,         ///< success (for a path query: "found")
  invalid_input,  ///< bad data given to the call; `message` names the item
  unreachable,    ///< start and goal are free but not connected
  start_blocked,  ///< the start lies in the blocked region (or outside the boundary)
  goal_blocked,   ///< the goal lies in the blocked region (or outside the boundary)
  cancelled,      ///< the request was cancelled before it finished
  in_progress,    ///< a sliced search that has not finished yet
  out_of_budget,  ///< a search stopped by its own limit (partial results only)
  not_found,      ///< a handle or id that does not name a live object
  partial,        ///< a partial path (asked for): it ends at the reached point closest to the goal
};

/// The contract's spelling of a status: "found", "unreachable", "start_blocked", ...
/// (`ok` is spelled "found" because that is what a path query reports).
const char* to_string(StatusCode code);

/// A status code plus a human-readable message naming what is wrong.
struct Status {
  StatusCode code = StatusCode::ok;
  std::string message;

  bool is_ok() const { return code == StatusCode::ok; }
  explicit operator bool() const { return is_ok(); }

  static Status success() { return {}; }
  static Status invalid(std::string why) { return {StatusCode::invalid_input, std::move(why)}; }
  static Status error(StatusCode code, std::string why) { return {code, std::move(why)}; }
};

}  // namespace navcore
