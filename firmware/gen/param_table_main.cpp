// reloki-param-table: prints firmware/src/reloki_param_table.c, the board's
// parameter catalogue as C data, from the station's parameter schema.
#include "ParamTableSource.h"

#include "ParameterSchema.h"

#include <iostream>

int main()
{
    std::cout << reloki::parameterTableSource(reloki::ParameterSchema::board());
    return std::cout ? 0 : 1;
}
