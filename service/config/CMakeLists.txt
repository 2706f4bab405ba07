# isa::config: the strict loading every configuration file shares (the plant's parameter
# file, isa-service.yaml, isa-sim's scenarios). A parameter set describes its fields once
# through a FieldVisitor (numbers and integers with their ranges, flags, texts, words);
# the YAML loader and the range validator are visitors; ConfigError names the key, the value
# and what is allowed. yaml-cpp is public: the loader's header takes a YAML::Node.
isa_add_library(config SOURCES src/field_visitor.cpp src/yaml_loader.cpp LINK yaml-cpp)
