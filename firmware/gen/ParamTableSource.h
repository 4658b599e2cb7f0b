#pragma once

#include <string>

namespace reloki {

class ParameterSchema;

/// The C source of firmware/src/reloki_param_table.c: the board's parameter
/// catalogue (firmware/include/reloki_params.h) as data, from `schema`.
std::string parameterTableSource(const ParameterSchema &schema);

} // namespace reloki
