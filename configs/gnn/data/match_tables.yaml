# MatchTables of emulated queries (ovsg.benchmarks.emulated) on ScanNet TRAIN scans, precomputed once
# and cached by their config (train/gnn_data.py). Val buildings: another seed of the train split.
_target_: train.gnn_data.GNNDataModule
buildings: 400
val_buildings: 20
queries_per_building: 20
data_seed: 1000
# query parser (as the benchmark: offline) or oracle (the generated graph)
parser: offline
# spatial scorer whose edge distances the tables hold (the engine's default: srp-rules)
spatial_scorer: srp-rules
# folder holding scannet/; null = $OVSG_DATA_ROOT or ../shared/data
data_root: null
# emulated query kinds trained on (ovsg.benchmarks.emulated.QUERY_KINDS: object-only, whole, chain, negation, size)
kinds: [object-only, whole, chain, negation, size]
cache_dir: ${paths.log_dir}/gnn/cache
batch_size: 64
seed: ${seed}
