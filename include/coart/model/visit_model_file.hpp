#pragma once
/// \file visit_model_file.hpp
/// visit_model_file(bytes, source, f): load a model file's bytes into the Model type its header
/// names (degree and max order, peek_model_file) and call f(model) with it. The types come from
/// visit_model_type (model/visit_model_type.hpp): all of them by default, or a part of them
/// (Types = ModelTypes<...>) in a program that splits its instantiations over translation units.
///
///     const std::string bytes = coart::detail::read_file(path);
///     coart::visit_model_file(bytes, path, [&]<class M>(const M& model) {
///       print(coart::total_fitting_error(model));
///     });
///
/// A file whose header is damaged, or of an order outside the types visited (a max order of 5
/// or 6, which Model allows but visit_model_type does not compile), is refused with a ParseError
/// naming the file.

#include <coart/model/model_file.hpp>
#include <coart/model/visit_model_type.hpp>

#include <string>
#include <string_view>

namespace coart {

/// ParseError naming `source` when Types does not hold a model file's degree and max order.
template <class Types = AllModelTypes>
void check_model_file_type(int degree, int max_order, const std::string& source) {
  if (max_order < Types::first_order || max_order > Types::last_order)
    throw ParseError(Location{source}, "max order " + std::to_string(max_order) +
                                           " is not supported (orders " +
                                           std::to_string(Types::first_order) + ".." +
                                           std::to_string(Types::last_order) + ")");
  if (degree < Types::first_degree || degree > Types::last_degree)
    throw ParseError(Location{source}, "degree " + std::to_string(degree) +
                                           " is not supported (degrees " +
                                           std::to_string(Types::first_degree) + ".." +
                                           std::to_string(Types::last_degree) + ")");
}

/// f(model) for the model in `bytes` (model_from_bytes, every check of the file format); its
/// result is the visit's. ParseError naming `source` for a bad file or a type outside Types.
template <class Types = AllModelTypes, class F>
decltype(auto) visit_model_file(std::string_view bytes, const std::string& source, F&& f) {
  const ModelFileHeader h = peek_model_file(bytes, source);
  check_model_file_type<Types>(h.degree, h.max_order, source);
  return Types::visit(h.degree, h.max_order,
                      [&]<class M>() { return f(model_from_bytes<M>(bytes, source)); });
}

}  // namespace coart
