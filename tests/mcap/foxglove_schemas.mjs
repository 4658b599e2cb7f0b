// Foxglove's well-known schemas as @foxglove/schemas publishes them, and a
// check of one message against the schema its channel names. Shared by the
// checks of the MCAP export (validate_foxglove_mcap.mjs) and of the live
// WebSocket server.
//   import { isWellKnown, validateMessage } from "./foxglove_schemas.mjs";
//   validateMessage("foxglove.SceneUpdate", message)  // null, or the first error
import Ajv from "ajv";
import Ajv2020 from "ajv/dist/2020.js";
import * as wellKnown from "@foxglove/schemas/jsonschema.js";

const ajv = new Ajv({ strict: false, allErrors: false });
const ajv2020 = new Ajv2020({ strict: false, allErrors: false });
const compiled = new Map();

/// The published JSON schema of "foxglove.SceneUpdate" and the like, or null.
export function wellKnownSchema(schemaName) {
  if (!schemaName?.startsWith("foxglove.")) return null;
  return wellKnown[schemaName.slice("foxglove.".length)] ?? null;
}

export function isWellKnown(schemaName) {
  return wellKnownSchema(schemaName) !== null;
}

function describe(errors) {
  const first = errors?.[0];
  return first ? `${first.instancePath || "/"} ${first.message} (${JSON.stringify(first.params)})` : "invalid";
}

/// Null when `message` (a parsed object) is valid under the published schema
/// of `schemaName`, else its first error as text.
export function validateMessage(schemaName, message) {
  let validate = compiled.get(schemaName);
  if (!validate) {
    const schema = wellKnownSchema(schemaName);
    if (!schema) return `${schemaName} is no well-known schema of @foxglove/schemas`;
    validate = ajv.compile(schema);
    compiled.set(schemaName, validate);
  }
  return validate(message) ? null : describe(validate.errors);
}

/// Checks a message against the schema text a channel advertised (its own
/// dialect, draft 2020-12 when it says so): null or the first error. A
/// schema that does not compile is an error too.
export function validateAgainstAdvertised(schemaText, message) {
  let validate = compiled.get(schemaText);
  if (!validate) {
    try {
      const schema = JSON.parse(schemaText);
      const dialect = String(schema.$schema ?? "").includes("2020-12") ? ajv2020 : ajv;
      validate = dialect.compile(schema);
    } catch (error) {
      return `the advertised schema does not compile: ${error.message}`;
    }
    compiled.set(schemaText, validate);
  }
  return validate(message) ? null : describe(validate.errors);
}
