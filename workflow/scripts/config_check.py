"""The config's schema errors said in one line that leads with the key (the Snakefile's validation).

Snakemake reports a schema violation as jsonschema's whole text: the failing sub-schema and the
offending section, about 60 lines for a misspelled key, with the key itself in the middle. A user needs
the key, its section and what to write instead; this module says that and nothing more."""

from __future__ import annotations

import difflib
import re

from jsonschema.exceptions import ValidationError
from snakemake.exceptions import WorkflowError


def _dotted(path) -> str:
    """sweep.shields[1]: the key as the user wrote it, list items by index."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _unexpected_keys(error: ValidationError) -> list[str]:
    known = set(error.schema.get("properties", {}))
    patterns = [re.compile(p) for p in error.schema.get("patternProperties", {})]
    instance = error.instance if isinstance(error.instance, dict) else {}
    return [k for k in instance if k not in known and not any(p.search(str(k)) for p in patterns)]


def describe(error: ValidationError) -> str:
    """One line (or one per misspelled key) for a violation of config.schema.yaml."""
    section = _dotted(error.absolute_path)
    if error.validator == "additionalProperties":
        valid = sorted(error.schema.get("properties", {}))
        where = f"section '{section}'" if section else "the top level"
        lines = []
        for key in _unexpected_keys(error) or ["?"]:
            full = f"{section}.{key}" if section else str(key)
            closest = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.6)
            hint = f"did you mean '{closest[0]}'?" if closest else f"the keys of {where}: {', '.join(valid)}"
            lines.append(f"config key '{full}' is not a key of {where}; {hint}")
        return "\n".join(lines)
    message = error.message if len(error.message) <= 300 else error.message[:300] + " ..."
    if error.validator in ("oneOf", "anyOf"):  # "... is not valid under any of the given schemas": say which
        message += f"; allowed: {_alternatives(error.schema)}"
    return f"config key '{section or '(top level)'}': {message}"


def _alternatives(schema) -> str:
    """What a oneOf/anyOf key accepts, e.g. "a number > 0, or 'auto'" (its description when it has one)."""
    if schema.get("description"):
        return " ".join(str(schema["description"]).split())
    said = []
    for branch in schema.get("oneOf", schema.get("anyOf", [])):
        if "const" in branch:
            said.append(repr(branch["const"]))
        elif "enum" in branch:
            said.append(" or ".join(map(repr, branch["enum"])))
        else:
            bounds = [f"> {branch['exclusiveMinimum']}" if "exclusiveMinimum" in branch else ""]
            bounds += [f">= {branch['minimum']}" if "minimum" in branch else ""]
            said.append(" ".join([f"a {branch.get('type', 'value')}", *filter(None, bounds)]))
    return ", or ".join(said)


def short_error(error: WorkflowError) -> WorkflowError:
    """The same failure, said by key; an error that is not a schema violation comes back unchanged."""
    # Snakemake raises its WorkflowError while handling jsonschema's error, which stays its context
    cause = error.__cause__ or error.__context__
    if not isinstance(cause, ValidationError):
        return error
    return WorkflowError(f"Error validating config file: {describe(cause)}")
