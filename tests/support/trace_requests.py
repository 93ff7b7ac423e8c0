"""What the Python tests share: a governor call of a trace as the request `ethos decide` reads."""


def as_request(schema, decision, character):
    """A governor call of `ethos run --format json` as a decision request: records, which the
    trace writes as lists in field order, become objects (by the policy's schema's $defs)."""
    defs = schema.get("$defs", {})
    inputs = schema["properties"]["blackboard"]["properties"]

    def value(v, s):
        for option in s.get("anyOf", [s]):
            if "$ref" in option and isinstance(v, list):
                record = defs[option["$ref"].split("/")[-1]]
                return {name: value(x, record["properties"][name]) for name, x in zip(record["properties"], v)}
        return v

    return {"character": character, "candidates": [c["action"] for c in decision["candidates"]],
            "blackboard": {name: value(v, inputs[name]) for name, v in decision["blackboard"].items()}}
