$schema: "https://json-schema.org/draft/2020-12/schema"
description: config.yaml of the isph-runup study
type: object
additionalProperties: false
required: [runup, convergence, timestep]
properties:
  scene_defaults:
    type: object
    description: scene keys (python -m isph keys) shared by every run; checked again by isph
  checkpoint_every_s:
    type: number
    exclusiveMinimum: 0
    description: >-
      runtime setting, not science: seconds of wall time between a run's restart files
      (default 60); a killed study started again resumes its runs from them
  runup:
    type: object
    additionalProperties: false
    required: [dr, dt, t_end, cases]
    properties:
      dr: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      dt: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      t_end:
        oneOf:
          - {type: number, exclusiveMinimum: 0}
          - {const: auto}
      tail:
        type: number
        minimum: 0.001
        maximum: 0.1
        description: the flume rule's tail, a fraction of a (scene key wave.tail; default 0.01)
      stop:
        enum: [t_end, receded]
        description: scene key stop; receded ends a run once its run-up has peaked and drawn back
      cases:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [test, a, d, slope]
          properties:
            test: {type: integer, minimum: 1}
            a: {type: number, exclusiveMinimum: 0}
            d: {type: number, exclusiveMinimum: 0}
            slope: {enum: ["1:1", "2:1", "4:1", "8:1", "vertical"]}
            paper_n_particles: {type: integer, minimum: 0}
  convergence:
    type: object
    additionalProperties: false
    required: [a, d, t_end, dt, spacings]
    properties:
      a: {type: number, exclusiveMinimum: 0}
      d: {type: number, exclusiveMinimum: 0}
      t_end: {type: number, exclusiveMinimum: 0}
      dt: {type: number, exclusiveMinimum: 0}
      spacings:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0}
  timestep:
    type: object
    additionalProperties: false
    required: [a, d, dr, t_end, steps, profile_time]
    properties:
      a: {type: number, exclusiveMinimum: 0}
      d: {type: number, exclusiveMinimum: 0}
      dr: {type: number, exclusiveMinimum: 0}
      t_end: {type: number, exclusiveMinimum: 0}
      steps:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
      profile_time: {type: number, minimum: 0}
