$schema: "https://json-schema.org/draft/2020-12/schema"
description: the cohort workflow's configuration (workflow/config.yaml)
type: object
additionalProperties: false
properties:
  subjects:
    type: string
    minLength: 1
    description: the subjects table, CSV (schemas/subjects.schema.yaml)
  results:
    type: string
    minLength: 1
    default: results
  bin:
    type: string
    default: ""
    description: the folder of bsfit, bsinfo, bsfibres, bsrender and bsosim; empty for PATH
  labels:
    type: string
    pattern: "^(all|-?[0-9]+(--?[0-9]+)?(,-?[0-9]+(--?[0-9]+)?)*)$"
    default: all
  map:
    type: string
    default: ""
  specific_tension:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
    default: 60
  fit_args:
    type: array
    items: {type: string}
    default: []
  architecture_fibres:
    type: integer
    minimum: 1
    maximum: 1000000
    default: 1000
    description: bsinfo --architecture --fibres, in each subject's whole solid file
  architecture_args:
    type: array
    items: {type: string}
    default: []
  picture_fibres:
    type: integer
    minimum: 1
    maximum: 10000000
    default: 300
    description: bsfibres -n, the fibres drawn in each subject's picture
  picture_view:
    type: string
    enum: [anterior, posterior, lateral, medial, superior, inferior, left, right]
    default: anterior
  picture_size:
    type: string
    pattern: "^[0-9]+,[0-9]+$"
    default: "800,600"
    description: bsrender --size W,H in pixels (16 to 8192 each)
  picture_args:
    type: array
    items: {type: string}
    default: []
  record_failures:
    type: boolean
    default: true
  parquet:
    type: boolean
    default: true
  threads:
    type: object
    additionalProperties: false
    default: {}
    properties:
      fit: {type: integer, minimum: 1, default: 2}
      measure: {type: integer, minimum: 1, default: 1}
      architecture: {type: integer, minimum: 1, default: 1}
      fibres: {type: integer, minimum: 1, default: 1}
      render: {type: integer, minimum: 1, default: 1}
      personalise: {type: integer, minimum: 1, default: 1}
  resources:
    description: per rule, mem_mb and runtime (minutes), the figures Snakemake hands a cluster
    type: object
    additionalProperties: false
    default: {}
    properties:
      fit: {$ref: "#/$defs/resources"}
      measure: {$ref: "#/$defs/resources"}
      architecture: {$ref: "#/$defs/resources"}
      fibres: {$ref: "#/$defs/resources"}
      render: {$ref: "#/$defs/resources"}
      personalise: {$ref: "#/$defs/resources"}
      gather: {$ref: "#/$defs/resources"}
required: [subjects]
$defs:
  resources:
    type: object
    additionalProperties: false
    properties:
      mem_mb: {type: integer, minimum: 1}
      runtime: {type: integer, minimum: 1}
