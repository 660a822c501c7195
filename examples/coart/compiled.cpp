// The one translation unit that compiles the functions of compiled.hpp for the tool.
#define COART_TOOL_COMPILED
#include "compiled.hpp"
