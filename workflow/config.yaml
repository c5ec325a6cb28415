# Settings of the mvtrack Snakemake workflow; override any of them on the command line with
# `--config key=value` (e.g. `--config data_root=/data/tsd sessions=1-5`).

# Dataset in the TSD layout: <data_root>/<session>/<trial>/sSSStTT.* (as `mvtrack batch`).
data_root: data
# Sessions and trials to process, as `mvtrack batch --sessions/--trials` ("1-5,8"; empty: all).
sessions: ""
trials: ""
# The mvtrack executable: a path, or a name found on PATH.
mvtrack: mvtrack
# Rig config YAML passed to every stage (empty: the built-in TSD rig).
rig_config: ""
# YOLO model exported to ONNX. With one, every camera video of a trial gets a detect job
# (its detections file is then an output); without, existing detections files are inputs.
model: ""
# Class names file for the model, when its metadata has none.
names: ""
# Threads of one detect job (inference; decoding runs beside it).
detect_threads: 2
# Dataset summary CSV (and a .png beside it); empty: <data_root>/mvtrack_workflow_summary.csv.
summary: ""
