# The packaged offline sentence encoder (384-d); every key but name is an encoder option.
name: minilm
# a local sentence-transformers folder; "" = the packaged all-MiniLM-L6-v2
model_path: ""
