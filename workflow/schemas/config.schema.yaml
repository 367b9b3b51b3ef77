$schema: "http://json-schema.org/draft-07/schema#"
description: Configuration of the densus study workflow (workflow/Snakefile).
type: object
required: [name, engine, analysis, systems]
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_.-]+$", description: "results go to results/<name>"}
  description: {type: string}
  results: {type: string, default: results}
  analyze: {type: string, description: "densus-analyze, relative to the repository root"}
  python: {type: string}
  pythonpath: {type: string, description: "densus Python module, relative to the repository root"}
  engine:
    type: object
    properties:
      integrator: {type: ["string", "null"],
                   description: "--integrator of the scene scripts, which check the name (null: leave it out, engine default)"}
      log_term: {type: boolean, default: false}
      threads_per_run: {type: integer, minimum: 1, default: 1}
      seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0},
              description: "every state point is run once per seed (run names end in _s<seed>); fit and collapse use all, predictions the seed average"}
      seed: {type: integer, minimum: 0,
             description: "one seed, the same as seeds: [seed] (give one of the two; neither: seed 1)"}
      dt_estimate:
        type: object
        description: time step per integrator, only for run-time estimates (the engine picks dt)
        default: {explicit: 2.0e-4, implicit: 4.89e-3, shardlow: 1.22e-3}
      seconds_per_particle_step: {type: number, exclusiveMinimum: 0, default: 3.0e-7}
    required: [threads_per_run]
  output:
    type: object
    description: "what a run writes (densus.output); intervals in strain units; snapshot or observable 0 or null: the scripts' default; profile_strain 0 or null: no in-run sums (profiles from the snapshots)"
    properties:
      profile_strain: {type: ["number", "null"], minimum: 0, default: 0.1}
      snapshot_strain: {type: ["number", "null"], minimum: 0, default: 2.0}
      observable_strain: {type: ["number", "null"], minimum: 0, default: 0.02}
      precision: {enum: [float32, float64], default: float32}
      compress: {type: boolean, default: true}
    additionalProperties: false
  analysis:
    type: object
    properties:
      bin_width: {type: number, exclusiveMinimum: 0, default: 1.0}
      phi: {type: string, enum: [centre, overlap], default: overlap,
            description: "local phi of the inhomogeneous points: by centre (the paper) or exact slab overlap (smooth in bins of width ~a)"}
      delta: {type: number, exclusiveMinimum: 0, default: 0.1}
      bootstrap: {type: integer, minimum: 0, default: 100}
      weights: {type: string, enum: [paper, optimum], default: paper}
      closure: {type: string, enum: [auto, f1a, f1b], default: auto}
      xi: {oneOf: [{type: number, minimum: 0}, {type: string, enum: [fit]}], default: 0,
           description: "Theta_s closure of predict: 0 = the paper's local one; a cooperativity length in a (nonlocal, docs/predict.md); fit = xi fitted on the system's training IH runs (--xi-fit)"}
      phi_JIH: {type: [number, "null"], default: null,
                description: "fix phi_J^IH of F1b and F3 in predict (--phi-JIH; 0.5 <= phi_J^IH < 0.74); null: the collapse's"}
  systems:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [particles, mu_p, homogeneous, inhomogeneous]
      properties:
        particles: {type: string, enum: [spheres, rods]}
        mu_p: {type: number, minimum: 0}
        aspect_ratio: {type: number, minimum: 1}
        delta: {type: number, exclusiveMinimum: 0,
                description: "du window +-delta for this system (default analysis.delta)"}
        homogeneous:
          type: object
          required: [n, aspect, shear_rate, strain]
          anyOf: [{required: [phi]}, {required: [viscous_number, phi_start]}]
          properties:
            phi: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 0.70}}
            viscous_number: {type: array, minItems: 1, items: {type: number, minimum: 1.0e-6, maximum: 1},
                             description: "pressure-imposed points: J = eta gammadot / P imposed through P (docs/pressure_control.md)"}
            max_pressure: {type: number, exclusiveMinimum: 0,
                           description: "pressure-imposed points: P at most this; below J = shear_rate / max_pressure the shear rate is J max_pressure"}
            phi_start:
              description: "packing of the pressure-imposed points: one per viscous_number, or one for all"
              oneOf:
                - {type: number, exclusiveMinimum: 0, maximum: 0.70}
                - {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 0.70}}
            n: {type: integer, minimum: 2}
            aspect: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0}}
            shear_rate: {type: number, exclusiveMinimum: 0, maximum: 0.01}
            dt: {type: number, exclusiveMinimum: 0,
                 description: "time step of this series (--dt), where the engine's automatic one is not stable; default: the engine's"}
            strain: {type: number, exclusiveMinimum: 0}
        inhomogeneous:
          type: object
          required: [phi_bar, box, kappa, strain]
          properties:
            phi_bar: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 0.70}}
            box: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0}}
            kappa: {type: number, exclusiveMinimum: 0}
            strain: {type: number, exclusiveMinimum: 0}
        unseen:
          type: object
          properties:
            kolmogorov:
              type: array
              items: {type: object, required: [phi_bar],
                      properties: {phi_bar: {type: number}, kappa: {type: number}, strain: {type: number},
                                   box: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0},
                                         description: "the run's own box (default: the inhomogeneous runs')"}}}
            two_harmonic:
              type: array
              items: {type: object, required: [phi_bar, kappa1, kappa2],
                      properties: {phi_bar: {type: number}, kappa1: {type: number},
                                   kappa2: {type: number}, strain: {type: number},
                                   box: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0}}}}
            profile:
              type: array
              description: "held-out runs driven by a tabulated periodic U(y): CSV with columns y, U over one period Ly (the box's), y in [0, Ly); path absolute or relative to the repository"
              items: {type: object, required: [phi_bar, profile],
                      properties: {phi_bar: {type: number}, profile: {type: string}, strain: {type: number},
                                   box: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0}},
                                   predict_nbins: {type: integer, minimum: 4}}}
