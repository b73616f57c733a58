# The workflow's --config keys (checked by snakemake.utils.validate in workflow/Snakefile).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: rvmedial cohort workflow configuration
type: object
properties:
  cohort:
    type: string
    description: a folder with one sub-folder per subject, or a CSV (subject,group,path[,landmarks,frame_time_ms])
  out:
    type: string
    description: the output folder (subjects/NAME per subject, cohort.csv, cohort_regions.csv, cohort.html)
  rvmedial:
    type: string
    description: the rvmedial executable (default rvmedial on PATH, else build/rvmedial of this checkout)
  threads:
    type: integer
    minimum: 1
    default: 2
    description: threads of each subject's run
  run_args:
    type: string
    default: ""
    description: options for every subject's run, as `rvmedial run` takes them
  subject_report:
    type: boolean
    default: true
    description: write each subject's report.html (about a second per subject)
  mem_mb:
    type: integer
    minimum: 1
    default: 4000
    description: memory per subject job on a cluster, MB (a 25-phase heart peaks near 700 MB)
  runtime_min:
    type: integer
    minimum: 1
    default: 60
    description: time limit per subject job on a cluster, minutes
required: [cohort, out]
additionalProperties: false
