//! `motus schema`: a JSON Schema (draft 2020-12) of the model format, for editors that
//! complete and check TOML through one (taplo, Even Better TOML: `#:schema FILE` or their
//! settings). Hand-written from the reader's key tables (motus-model `read.rs`); a test keeps
//! the two in step (tests/cli_tools_schema.rs) and validates every bundled example.

use std::io::Write;

#[derive(Debug, clap::Args)]
pub struct SchemaArgs {}

/// The schema. An expression is a string, or a number written as TOML's number.
pub const SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "$id": "motus-model.schema.json",
  "title": "motus model",
  "description": "A model file of motus (docs/model-format.md): particles, coordinates, forces, reactions, initial values and simulation settings.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "name": { "type": "string", "description": "The model's name, shown in every output." },
    "source": { "type": "string", "description": "Where it comes from, e.g. the chapter's equation (6.67b)." },
    "mass": { "$ref": "#/$defs/expression", "description": "The particle's mass (a one-particle model)." },
    "parameters": {
      "type": "object",
      "description": "Named constants: a number, or a table with its value, unit and meaning.",
      "additionalProperties": { "$ref": "#/$defs/parameter" }
    },
    "coordinates": { "$ref": "#/$defs/coordinates" },
    "unknowns": {
      "type": "object",
      "description": "The reactions to solve for, each with what it is.",
      "additionalProperties": { "type": "string" }
    },
    "forces": { "$ref": "#/$defs/forces" },
    "frame": {
      "type": "object",
      "description": "A moving reference frame: its rotation and the acceleration of its origin.",
      "additionalProperties": false,
      "properties": {
        "angular_velocity": { "$ref": "#/$defs/expression" },
        "origin_acceleration": { "$ref": "#/$defs/expression" },
        "fictitious": {
          "type": "array",
          "description": "The fictitious forces kept (all of them when absent).",
          "items": { "enum": ["coriolis", "centripetal", "euler", "translation"] }
        }
      }
    },
    "frames": {
      "type": "object",
      "description": "A chain of frames by name, each within its parent (the innermost is the particles' frame).",
      "additionalProperties": {
        "type": "object",
        "additionalProperties": false,
        "properties": {
          "parent": { "type": "string", "description": "The frame this one moves in (none: an inertial frame)." },
          "angular_velocity": { "$ref": "#/$defs/expression" },
          "origin_acceleration": { "$ref": "#/$defs/expression" },
          "origin_velocity": { "$ref": "#/$defs/expression" },
          "orientation": {
            "type": "object",
            "description": "A constant rotation of the axes relative to the parent's at t = 0.",
            "additionalProperties": false,
            "properties": { "axis": { "$ref": "#/$defs/expression" }, "angle": { "$ref": "#/$defs/expression" } }
          },
          "fictitious": {
            "type": "array",
            "description": "This frame's fictitious forces kept (all of them when absent).",
            "items": { "enum": ["coriolis", "centripetal", "euler", "translation"] }
          }
        }
      }
    },
    "outputs": {
      "type": "object",
      "description": "Named quantities of the state: an expression, or one with its unit and meaning.",
      "additionalProperties": {
        "anyOf": [
          { "$ref": "#/$defs/expression" },
          {
            "type": "object",
            "additionalProperties": false,
            "properties": {
              "expr": { "$ref": "#/$defs/expression" },
              "unit": { "type": "string" },
              "about": { "type": "string" }
            }
          }
        ]
      }
    },
    "initial": {
      "type": "object",
      "description": "Initial values of the coordinates and their rates (\"x'\"): numbers or expressions of the parameters.",
      "additionalProperties": { "$ref": "#/$defs/expression" }
    },
    "simulate": {
      "type": "object",
      "description": "Settings of motus simulate (the command line overrides them).",
      "additionalProperties": false,
      "properties": {
        "t0": { "type": "number" },
        "t_end": { "type": "number" },
        "dt": { "type": "number" },
        "method": { "type": "string" },
        "rtol": { "type": "number" },
        "atol": { "type": "number" },
        "max_steps": { "type": "integer" },
        "max_step": { "type": "number" },
        "stop_when": {
          "anyOf": [{ "type": "string" }, { "type": "array", "items": { "type": "string" } }],
          "description": "A condition such as \"y < 0\" (or several) that ends the run."
        },
        "record_when": {
          "anyOf": [{ "type": "string" }, { "type": "array", "items": { "type": "string" } }],
          "description": "A condition such as \"phi' < 0\" (or several) whose every crossing is recorded (time and state) without stopping."
        }
      }
    },
    "particles": {
      "type": "object",
      "description": "The particles of a model of several, by name.",
      "additionalProperties": {
        "type": "object",
        "additionalProperties": false,
        "properties": {
          "mass": { "$ref": "#/$defs/expression" },
          "coordinates": { "$ref": "#/$defs/coordinates" },
          "forces": { "$ref": "#/$defs/forces" }
        }
      }
    },
    "constraints": {
      "type": "object",
      "description": "Implicit constraints phi = 0: an expression, or one with its multiplier's name.",
      "additionalProperties": {
        "anyOf": [
          { "type": "string" },
          {
            "type": "object",
            "additionalProperties": false,
            "properties": { "expr": { "type": "string" }, "multiplier": { "type": "string" } }
          }
        ]
      }
    }
  },
  "$defs": {
    "expression": { "type": ["string", "number"], "description": "An expression (motus syntax), or a number." },
    "parameter": {
      "anyOf": [
        { "type": "number" },
        {
          "type": "object",
          "additionalProperties": false,
          "properties": {
            "value": { "type": "number" },
            "unit": { "type": "string" },
            "about": { "type": "string" },
            "positive": { "type": "boolean" }
          }
        }
      ]
    },
    "forces": {
      "type": "object",
      "description": "Forces by name, each a vector expression (weight = \"-m*g*j\").",
      "additionalProperties": { "$ref": "#/$defs/expression" }
    },
    "coordinates": {
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "system": { "enum": ["cartesian", "cylindrical", "spherical", "intrinsic"] },
        "fixed": {
          "type": "object",
          "description": "Coordinates held as expressions of t and the parameters.",
          "additionalProperties": { "$ref": "#/$defs/expression" }
        },
        "curvature": { "$ref": "#/$defs/expression", "description": "Intrinsic coordinates: the path's curvature in s." },
        "path": {
          "type": "array",
          "description": "Intrinsic coordinates: the path's position in s, three expressions.",
          "items": { "$ref": "#/$defs/expression" }
        },
        "frame": { "type": "string", "description": "The frame of [frames] the coordinates are measured in." },
        "names": { "type": "array", "items": { "type": "string" }, "description": "A particle of several: its coordinates' names." },
        "origin": { "type": "string", "description": "A particle of several: the particle its coordinates are measured from." }
      }
    }
  }
}
"##;

pub fn run(_args: &SchemaArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    out.write_all(SCHEMA.as_bytes())?;
    Ok(0)
}
