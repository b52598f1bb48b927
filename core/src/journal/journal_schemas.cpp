// JSON Schema texts of the journal's channels (journal_schemas.hpp).
#include "journal_schemas.hpp"

namespace mitl::journal_detail {

const std::string_view kRunSchema = R"json({
  "title": "mitl.JournalRun",
  "description": "How a run started: the scenario file's text, the overrides and faults, the roster",
  "type": "object",
  "properties": {
    "format": {"const": "mitl-journal/1"},
    "writer": {"type": "string"},
    "scenario_file": {"type": "string"},
    "scenario_yaml": {"type": "string"},
    "exchange": {"enum": ["paper", "eager", "direct"]},
    "agile_strategy": {"enum": ["partition", "staggered"]},
    "faults": {"type": "object", "properties": {
      "loss": {"type": "number", "minimum": 0, "maximum": 1},
      "seed": {"type": "integer", "minimum": 0},
      "delay": {"type": "object", "additionalProperties": {"type": "integer", "minimum": 0}}},
      "required": ["loss", "seed", "delay"]},
    "lookahead": {"type": "boolean"},
    "ticks_per_unit": {"type": "integer", "minimum": 1},
    "end_tick": {"type": "integer", "minimum": 0},
    "lockstep_from": {"type": "object", "additionalProperties": {"type": "integer", "minimum": 0}},
    "never_joined": {"type": "array", "items": {"type": "string"}},
    "tasks": {"type": "array", "items": {"type": "object", "properties": {
      "at": {"type": "integer", "minimum": 0}, "robot": {"type": "string"}, "mission": {"type": "string"}},
      "required": ["at", "robot", "mission"]}},
    "roster": {"type": "array", "items": {"type": "string"}},
    "run": {"type": "object"}
  },
  "required": ["format", "writer", "scenario_file", "scenario_yaml", "exchange", "agile_strategy", "faults",
               "lookahead", "ticks_per_unit", "end_tick", "lockstep_from", "never_joined", "roster", "run"]
})json";

const std::string_view kTicksSchema = R"json({
  "title": "mitl.TickBatch",
  "description": "Ticks from..to advanced: cells that changed ([tick, robot index in the roster, row, col]) and the trace events recorded (docs/trace.md)",
  "type": "object",
  "properties": {
    "from": {"type": "integer", "minimum": 1},
    "to": {"type": "integer", "minimum": 1},
    "moves": {"type": "array", "items": {"type": "array", "items": {"type": "integer"}, "minItems": 4, "maxItems": 4}},
    "events": {"type": "array", "items": {"type": "object", "properties": {"tick": {"type": "integer"}, "type": {"type": "string"}},
                                          "required": ["tick", "type"]}},
    "given": {"type": "array", "items": {"type": "array", "items": [{"type": "integer", "minimum": 0}, {"type": "integer", "minimum": 0},
              {"type": "string"}], "minItems": 3, "additionalItems": false}}
  },
  "required": ["from", "to", "moves", "events"]
})json";

const std::string_view kRoundSchema = R"json({
  "title": "mitl.Round",
  "description": "A closed round: the observation sent to every robot asked and the decision received from each (a robot without one missed its deadline)",
  "type": "object",
  "$defs": {
    "cell": {"type": "array", "items": {"type": "integer"}, "minItems": 2, "maxItems": 2},
    "message": {"type": "object", "properties": {
      "sender": {"type": "string"}, "recipient": {"type": "string"}, "seq": {"type": "integer", "minimum": 0},
      "kind": {"enum": ["requests", "ack"]}, "ack_seq": {"type": "integer", "minimum": 0},
      "accepted": {"type": "array", "items": {"type": "boolean"}},
      "requests": {"type": "array", "items": {"type": "object", "properties": {
        "origin": {"type": "string"}, "target": {"type": "string"}, "formula": {"type": "string"}},
        "required": ["origin", "target", "formula"]}}},
      "required": ["sender", "recipient", "seq", "kind"]}
  },
  "properties": {
    "tick": {"type": "integer", "minimum": 0},
    "observations": {"type": "object", "additionalProperties": {"type": "object", "properties": {
      "tick": {"type": "integer"}, "cell": {"$ref": "#/$defs/cell"},
      "linked": {"type": "array", "items": {"type": "string"}},
      "inbox": {"type": "array", "items": {"$ref": "#/$defs/message"}},
      "tasks": {"type": "array", "items": {"type": "string"}}},
      "required": ["tick", "cell", "linked", "inbox"]}},
    "decisions": {"type": "object", "additionalProperties": {"type": "object", "properties": {
      "tick": {"type": "integer"}, "next": {"$ref": "#/$defs/cell"},
      "outbox": {"type": "array", "items": {"$ref": "#/$defs/message"}},
      "reports": {"type": "array", "items": {"type": "object", "properties": {
        "kind": {"enum": ["plan", "replan", "no_solution", "task"]}, "accepted": {"type": "boolean"}, "mission": {"type": "string"},
        "requests": {"type": "array", "items": {"type": "string"}},
        "outcomes": {"type": "array", "items": {"type": "object", "properties": {
          "accepted": {"type": "boolean"}, "reason": {"type": "integer", "minimum": 0, "maximum": 5}, "detail": {"type": "string"}},
          "required": ["accepted", "reason", "detail"]}}},
        "required": ["kind", "accepted", "mission", "requests", "outcomes"]}},
      "quiet_until": {"type": "integer"},
      "moves": {"type": "array", "items": {"type": "array", "items": {"type": "integer"}, "minItems": 3, "maxItems": 3}}},
      "required": ["tick", "next", "outbox", "reports", "quiet_until", "moves"]}}
  },
  "required": ["tick", "observations", "decisions"]
})json";

const std::string_view kEndSchema = R"json({
  "title": "mitl.RunEnd",
  "description": "The end of a run: its length in ticks, the verdict (as in the trace) and the trace's run object",
  "type": "object",
  "properties": {
    "ticks": {"type": "integer", "minimum": 1},
    "verdict": {"type": "object"},
    "run": {"type": "object"}
  },
  "required": ["ticks", "verdict", "run"]
})json";

const std::string_view kSceneSchema = R"json({
  "title": "foxglove.SceneUpdate",
  "description": "An update to the entities displayed in a 3D scene (the fields mitl-coord writes)",
  "type": "object",
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0},
             "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"]},
    "vec3": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}},
             "required": ["x", "y", "z"]},
    "pose": {"type": "object", "properties": {"position": {"$ref": "#/$defs/vec3"}, "orientation": {"type": "object",
             "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}},
             "required": ["x", "y", "z", "w"]}}, "required": ["position", "orientation"]},
    "color": {"type": "object", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"},
              "a": {"type": "number"}}, "required": ["r", "g", "b", "a"]},
    "cube": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vec3"},
             "color": {"$ref": "#/$defs/color"}}, "required": ["pose", "size", "color"]},
    "line": {"type": "object", "properties": {"type": {"enum": [0, 1, 2]}, "pose": {"$ref": "#/$defs/pose"},
             "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"},
             "points": {"type": "array", "items": {"$ref": "#/$defs/vec3"}}, "color": {"$ref": "#/$defs/color"},
             "colors": {"type": "array", "items": {"$ref": "#/$defs/color"}},
             "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}},
             "required": ["type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"]},
    "text": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "billboard": {"type": "boolean"},
             "font_size": {"type": "number"}, "scale_invariant": {"type": "boolean"}, "color": {"$ref": "#/$defs/color"},
             "text": {"type": "string"}}, "required": ["pose", "billboard", "font_size", "scale_invariant", "color", "text"]},
    "entity": {"type": "object", "properties": {
      "timestamp": {"$ref": "#/$defs/time"}, "frame_id": {"type": "string"}, "id": {"type": "string"},
      "lifetime": {"$ref": "#/$defs/time"}, "frame_locked": {"type": "boolean"},
      "metadata": {"type": "array", "items": {"type": "object", "properties": {"key": {"type": "string"},
                   "value": {"type": "string"}}, "required": ["key", "value"]}},
      "arrows": {"type": "array", "maxItems": 0}, "cubes": {"type": "array", "items": {"$ref": "#/$defs/cube"}},
      "spheres": {"type": "array", "maxItems": 0}, "cylinders": {"type": "array", "maxItems": 0},
      "lines": {"type": "array", "items": {"$ref": "#/$defs/line"}}, "triangles": {"type": "array", "maxItems": 0},
      "texts": {"type": "array", "items": {"$ref": "#/$defs/text"}}, "models": {"type": "array", "maxItems": 0}},
      "required": ["timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows", "cubes", "spheres",
                   "cylinders", "lines", "triangles", "texts", "models"]}
  },
  "properties": {
    "deletions": {"type": "array", "maxItems": 0},
    "entities": {"type": "array", "items": {"$ref": "#/$defs/entity"}}
  },
  "required": ["deletions", "entities"]
})json";

const std::string_view kLogSchema = R"json({
  "title": "foxglove.Log",
  "description": "A log message",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0},
                  "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"]},
    "level": {"enum": [0, 1, 2, 3, 4, 5]},
    "message": {"type": "string"},
    "name": {"type": "string"},
    "file": {"type": "string"},
    "line": {"type": "integer", "minimum": 0}
  },
  "required": ["timestamp", "level", "message", "name", "file", "line"]
})json";

}  // namespace mitl::journal_detail
