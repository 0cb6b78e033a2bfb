// What the store keeps: sessions, the pose pairs received for them, and their solves.
//
// Conventions:
// - Times are milliseconds since the Unix epoch, UTC (`_ms`); the API formats them as RFC 3339.
// - Poses are canonical: T_base_flange and T_cam_target in metres (solver/geometry.h),
//   converted from the client's units by the API layer before they reach the store.
// - JSON text (`_json`) is produced and parsed by the API layer; the store checks only that it is
//   well-formed JSON and keeps it byte for byte.
// - Settings are enums here; the database keeps them as text, spelled as the API spells them
//   (solver/setting_names.h and the tables in records.cc). A stored name the program does not know
//   makes the read fail with kCorrupt naming the column and the value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/geometry.h"
#include "solver/hand_eye.h"
#include "solver/motions.h"
#include "solver/units.h"

namespace handeye::storage {

// Where a session is in its life; set by the daemon, not derived by the store.
// DO NOT CHANGE THE NAMES: they are stored as text and are part of the HTTP contract.
// kInconsistent: the solve was refused because the data contradict themselves (a unit mistake).
enum class SessionState {
  kCollecting,
  kReady,
  kSolving,
  kSolved,
  kDegenerate,
  kFailed,
  kInconsistent
};

enum class SolveTrigger { kAuto, kManual };

std::string_view SessionStateName(SessionState state);  // "collecting", ...
std::optional<SessionState> ParseSessionState(std::string_view name);
std::string_view SolveTriggerName(SolveTrigger trigger);  // "auto" | "manual"
std::optional<SolveTrigger> ParseSolveTrigger(std::string_view name);

// What a session takes (issue 16): pose pairs, or two unsynchronised streams of timed samples
// (the API's `"pairing": "stream"`), time-aligned by the solve.
enum class Intake { kPairs, kStream };
std::string_view IntakeName(Intake intake);  // "pairs" | "stream"
std::optional<Intake> ParseIntake(std::string_view name);

// The two streams of a stream session: the robot's T_base_flange, the camera's T_cam_target.
enum class StreamKind { kRobot, kCamera };
std::string_view StreamKindName(StreamKind kind);  // "robot" | "camera"
std::optional<StreamKind> ParseStreamKind(std::string_view name);

// The session's default solver choice (schema SolverSettings in api/openapi.yaml).
struct SolverSettings {
  Method method = Method::kIdq;
  TranslationNorm translation_norm = TranslationNorm::kLinf;
  bool refine = true;               // maximum-likelihood refinement after the closed form (issue 5)
  std::string options_json = "{}";  // free-form further options, a JSON object (schema v2)
};

// When the daemon solves by itself (docs/conventions.md "When a solve is possible" for the
// thresholds).
struct AutoSolveSettings {
  bool enabled = true;
  double min_rotation_deg = 5.0;
  double min_axis_angle_deg = 10.0;
};

// What a client chooses when it creates a session.
struct SessionSpec {
  std::string name;
  Configuration configuration = Configuration::kEyeInHand;
  LengthUnit length_unit = LengthUnit::kMetre;  // of the poses as the client sends and reads them
  AngleUnit angle_unit = AngleUnit::kRadian;
  Pairing pairing = Pairing::kAll;  // stream sessions form all pairs of the samples they use
  Intake intake = Intake::kPairs;
  SolverSettings solver;
  AutoSolveSettings auto_solve;
};

struct Session {
  std::string id;  // server-generated: 16 characters of lower-case RFC 4648 base32, URL-safe
  SessionSpec spec;
  SessionState state = SessionState::kCollecting;
  std::string state_reason;  // why the state is what it is, for a person ("needs 2 more motions")
  std::int64_t pair_count = 0;   // pairs stored, excluded ones included; the next pair's index
  std::int64_t solve_count = 0;  // solves stored; the latest solve's number
  std::int64_t robot_sample_count = 0;  // stream sessions: samples stored per stream
  std::int64_t camera_sample_count = 0;
  std::int64_t created_at_ms = 0;
  std::int64_t updated_at_ms = 0;
  // Starts at 1 and grows by one on every change to the session, its pairs or its solves (the HTTP
  // ETag). A batch made only of duplicates changes nothing and leaves it alone.
  std::int64_t revision = 0;
};

// A pair's client id is at most this many bytes (the API refuses longer ones with 422).
inline constexpr std::size_t kMaxClientIdBytes = 256;

// Two poses of one pair are the same content when every entry of both canonical matrices agrees
// within this (and the exclusion flag is the same): a resent pair, not a different stop.
inline constexpr double kSamePoseTolerance = 1e-12;

// One pair as handed to AppendPairs.
struct NewPair {
  // The client's key, at most kMaxClientIdBytes; unique within a session when present.
  std::optional<std::string> client_id;
  std::string received_json;  // the pair exactly as received (a JSON object)
  Pose T_base_flange;         // canonical, metres; every entry finite
  Pose T_cam_target;
};

struct PairRecord {
  std::int64_t index = 0;  // 0-based arrival order within the session, dense, never reused
  std::optional<std::string> client_id;
  std::string received_json;
  Pose T_base_flange;
  Pose T_cam_target;
  bool excluded = false;  // left out of solves (PATCH .../poses/{index})
  std::int64_t received_at_ms = 0;
};

// A pair of a batch whose client id is already taken by a pair of different content: stored
// before (index >= 0), or earlier in the same batch (index -1, `earlier_position` names it).
struct PairConflict {
  std::size_t position = 0;  // in the batch, 0-based
  std::string client_id;
  std::int64_t index = -1;
  std::size_t earlier_position = 0;
  std::string reason;  // for a person: which content differs
};

// The outcome of one AppendPairs batch, pair by pair in the order given. With `conflict` set,
// nothing of the batch was stored and `items` is empty.
struct AppendOutcome {
  struct Item {
    std::int64_t index = 0;  // the index assigned, or for a duplicate the index its id already has
    bool duplicate = false;  // the id was stored before, or appeared earlier in this same batch
  };
  std::vector<Item> items;
  int accepted = 0;           // pairs stored by this call
  int duplicates = 0;         // pairs acknowledged but not stored
  std::int64_t revision = 0;  // the session's revision after the batch
  std::optional<PairConflict> conflict;
};

// One timed sample of a stream as handed to AppendStreamSamples. A stream holds at most one sample
// per time: a resent sample (same `t_s`, same pose within kSamePoseTolerance) is a duplicate, a
// different pose at a stored time a conflict.
struct NewStreamSample {
  double t_s = 0.0;           // on the sender's clock, seconds; finite
  std::string received_json;  // the sample exactly as received (a JSON object)
  Pose pose;                  // canonical, metres: T_base_flange (robot), T_cam_target (camera)
};

struct StreamSampleRecord {
  std::int64_t index = 0;  // 0-based arrival order within its stream, dense
  double t_s = 0.0;
  std::string received_json;
  Pose pose;
  std::int64_t received_at_ms = 0;
};

// A stream session and both its streams (each in time order), read in one snapshot.
struct SessionStreams {
  Session session;
  std::vector<StreamSampleRecord> robot;
  std::vector<StreamSampleRecord> camera;
};

// A solve to record; the store assigns its number and time.
struct NewSolve {
  SolveTrigger trigger = SolveTrigger::kManual;
  Method method = Method::kIdq;
  std::string options_json = "{}";  // the options the solve ran with, a JSON object
  std::string calibration_json;     // schema Calibration in api/openapi.yaml
  // When set, the session's state and reason are updated in the same transaction (unless the
  // solve is stale, see Store::AddSolve).
  std::optional<SessionState> new_state;
  std::string new_state_reason;
  // The session revision the solve read its pairs at (SessionPairs::session.revision); unset:
  // unknown, never stale.
  std::optional<std::int64_t> read_revision;
};

struct SolveRecord {
  std::int64_t number = 0;  // 1-based within the session, in the order solves were stored
  SolveTrigger trigger = SolveTrigger::kManual;
  Method method = Method::kIdq;
  std::string options_json;
  std::string calibration_json;
  std::int64_t created_at_ms = 0;
  std::int64_t read_revision = 0;  // the session revision its pairs were read at (0: unknown)
  // The session's pairs changed between that revision and the solve's storing: kept in the history,
  // never the latest calibration.
  bool stale = false;
};

// A session and all its pairs (excluded ones included, in index order), read in one snapshot:
// `session.revision` is the revision these pairs are at.
struct SessionPairs {
  Session session;
  std::vector<PairRecord> pairs;
};

// A verification (issue 15): a pose pair measured after a solve and tested against the X and Y of
// that solve. Never part of a solve. The store keeps the test's outcome as the API wrote it.
struct NewVerification {
  std::int64_t solve_number = 0;  // the solve it was tested against
  std::string received_json;      // the pair exactly as received (a JSON object)
  std::string result_json;        // the test's outcome (a JSON object)
  bool drifted = false;           // the verdict
};

struct VerificationRecord {
  std::int64_t index = 0;  // 0-based arrival order within the session, dense
  std::int64_t solve_number = 0;
  std::string received_json;
  std::string result_json;
  bool drifted = false;
  std::int64_t created_at_ms = 0;
};

// A verification's verdict and time alone (the drift state is derived from these).
struct Verdict {
  bool drifted = false;
  std::int64_t created_at_ms = 0;
};

// One page of a keyset-paginated list. `next_cursor` is opaque to callers; it is empty when this is
// the last page, and otherwise fetches the page after this one even if rows were added meanwhile.
template <typename T>
struct Page {
  std::vector<T> items;
  std::optional<std::string> next_cursor;
};

}  // namespace handeye::storage
