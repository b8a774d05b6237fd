$schema: "https://json-schema.org/draft/2020-12/schema"
description: one row of the subjects table (CSV; empty cells are absent)
type: object
additionalProperties: false
properties:
  subject:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    description: the subject's id, a folder name under results/
  segmentation:
    type: string
    minLength: 1
    description: the label volume (.nii, .nii.gz, .nrrd, .mha, .vti)
  label_table:
    type: string
    description: its label names (3D Slicer, ITK-SNAP, CSV or JSON table), for bsfit --label-names
  model:
    type: string
    description: an OpenSim model (.osim) to personalise
  body_mass:
    type: number
    exclusiveMinimum: 0
    description: kg
  height:
    type: number
    exclusiveMinimum: 0
    maximum: 3
    description: m
  labels:
    type: string
    pattern: "^(all|-?[0-9]+(--?[0-9]+)?(,-?[0-9]+(--?[0-9]+)?)*)$"
    description: the labels to fit (default the config's labels)
  map:
    type: string
    description: the muscle map for this subject's model (default the config's map)
required: [subject, segmentation]
