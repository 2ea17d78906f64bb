#pragma once
// The YAML/JSON members of io::Block<T> and make_block<T>(): include in the .cpp that registers T.
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/param_block.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn::io {

template <class T>
void Block<T>::accept(YamlReader& a) {
  value.visit(a);
}
template <class T>
void Block<T>::accept(JsonWriter& a) {
  value.visit(a);
}

template <class T>
std::unique_ptr<schema::ParamBlock> make_block() {
  return std::make_unique<Block<T>>();
}

}  // namespace trackdyn::io
