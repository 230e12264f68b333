- id: p2cfg-validate
  name: p2cfg validate
  description: >-
    Validate p2cfg robot parameter files, FLASH images, fleet files and vendor .rop files
    against their JSON Schemas (the files `p2cfg validate DIR` checks: *.yaml, *.yml, *.rop).
  entry: p2cfg validate
  language: python
  # the same files `validate DIR` walks, in any case: pre-commit tags no type for .rop
  files: '(?i)\.(ya?ml|rop)$'
  types: [file]
  require_serial: true
  minimum_pre_commit_version: 2.9.0
