# Redocly lint configuration for openapi.yaml (tests/api/run.sh): the
# recommended rules with every warning an error, less three that cannot judge
# this API correctly.
extends:
  - recommended-strict
rules:
  # tools/apilint/check.mjs validates every example, with all of schemas/
  # loaded; Redocly resolves a schema file's $refs against its $id
  # (https://railvib.dev/schemas/...) and cannot find the sibling files.
  no-invalid-media-type-examples: off
  # "required" inside oneOf / if branches naming members declared beside them
  # (ground.schema.json's two ways of giving a material) is plain JSON Schema.
  no-required-schema-properties-undefined: off
  # /healthz and /metrics have no client error to answer.
  operation-4xx-response: off
