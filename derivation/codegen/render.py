"""Renders generated files from Jinja2 templates (codegen/templates/).

The third of three steps (plan, print, render).  The templates hold the layout of each
kind of file; this module turns a FunctionPlan into the strings they place (printing
every expression with ScalarCxxPrinter) and fills them in.  clang-format (formatter.py)
lays the result out afterwards, so templates need not care about line lengths.
"""

import os
import re

import jinja2

from .printer import MATH_FUNCTIONS, ScalarCxxPrinter

TEMPLATES = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'templates')

# Statements longer than this many characters have their long parenthesised parts and
# function arguments hoisted into temporaries (readability, and clang-format time).
PART_LIMIT = 200


def camel_case(snake):
    return ''.join(part[:1].upper() + part[1:] for part in snake.split('_') if part)


def snake_case(camel):
    return re.sub(r'(?<!^)(?=[A-Z])', '_', camel).lower()


def _cpp_string(text):
    return '"%s"' % text.replace('\\', '\\\\').replace('"', '\\"')


def _cpp_double(value):
    return '0.0' if value is None else repr(float(value))


_ENVIRONMENT = jinja2.Environment(
    loader=jinja2.FileSystemLoader(TEMPLATES), undefined=jinja2.StrictUndefined,
    trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True, autoescape=False)
_ENVIRONMENT.filters.update(camel=camel_case, cpp_string=_cpp_string, cpp_double=_cpp_double,
                            cpp_bool=lambda value: 'true' if value else 'false')


def render(template, **context):
    return _ENVIRONMENT.get_template(template).render(**context)


def header_path(model, spec):
    return '%s/%s.h' % (model.name, snake_case(spec.name))


def _matrix_type(rows, cols, scalar='Scalar'):
    return 'Eigen::Matrix<%s, %d, %d>' % (scalar, rows, cols)


def _parameters(spec, scalar='Scalar', defaults=True):
    params = []
    for arg in spec.arguments:
        if arg.scalar:
            params.append('const %s& %s' % (scalar, arg.name))
        else:
            params.append('const %s& %s' % (_matrix_type(arg.size, 1, scalar), arg.name))
    if not spec.return_value:
        default = ' = nullptr' if defaults else ''
        for out in spec.outputs:
            kind = scalar if out.scalar else _matrix_type(*out.shape, scalar)
            params.append('%s* const %s%s' % (kind, out.name, default))
    return params


def _return_type(spec, scalar='Scalar'):
    if not spec.return_value:
        return 'void'
    out = spec.outputs[0]
    return scalar if out.scalar else _matrix_type(*out.shape, scalar)


# Width of a name list's lines in the documentation comment, without its ' * ' prefix: the
# generated layout's 100 columns.
_DOC_WIDTH = 97


def _wrapped_names(names, indent='    '):
    """'[a, b, ...]' broken at commas into lines of at most _DOC_WIDTH, continuation
    lines aligned after the bracket (clang-format does not reflow generated comments)."""
    lines, line = [], indent + '['
    for i, name in enumerate(names):
        item = name + (', ' if i + 1 < len(names) else ']')
        if len(line) + len(item.rstrip()) > _DOC_WIDTH and line.strip() != '[':
            lines.append(line.rstrip())
            line = indent + ' ' + item
        else:
            line += item
    lines.append(line.rstrip())
    return lines


def _doc(spec, plan):
    lines = spec.description.strip().split('\n') + ['', 'Arguments:']
    for arg in spec.arguments:
        if arg.scalar:
            lines.append('  %s: scalar, %s' % (arg.name, arg.description))
        else:
            lines.append('  %s: (%dx1) %s' % (arg.name, arg.size, arg.description))
            if arg.component_names:
                lines += _wrapped_names(arg.component_names)
    lines.append('Returns:' if spec.return_value else
                 'Outputs (each is computed only when its pointer is non-null):')
    for out in spec.outputs:
        if out.scalar:
            lines.append('  %s: scalar, %s' % (out.name, out.description))
        else:
            lines.append('  %s: (%dx%d) %s' % ((out.name,) + out.shape + (out.description,)))
    lines += ['', 'Total ops %s: %d (%s).' % (
        'after CSE' if spec.use_cse else 'without CSE', plan.total_ops,
        ', '.join('%s %d' % (o.name, p.ops) for o, p in zip(spec.outputs, plan.outputs)))]
    return [line.rstrip() for line in lines]


def _symbol_names(spec):
    names = {}
    for arg in spec.arguments:
        if arg.given:  # expressions the caller computed (spec.Argument.given)
            for i, expr in enumerate(arg.given):
                names[expr] = '%s(%d)' % (arg.name, i)
        elif arg.scalar:
            names[arg.symbols[0]] = arg.name
        else:
            for i, s in enumerate(arg.symbols):
                names[s] = '%s(%d)' % (arg.name, i)
    return names


def _printed_blocks(spec, plan, printer, hoist):
    guards = {k: 'want_%s' % out.name for k, out in enumerate(spec.outputs)}
    blocks = []
    for block in plan.blocks:
        condition = None if block.users is None else ' || '.join(guards[k] for k in sorted(block.users))
        blocks.append({'condition': condition,
                       'terms': [{'name': str(t.symbol), 'statement': printer.statement(t.expr, hoist)}
                                 for t in block.terms]})
    return blocks


def _printed_outputs(spec, plan, printer, hoist):
    outputs = []
    for out, out_plan in zip(spec.outputs, plan.outputs):
        rows, cols = out.shape
        entries = [{'index': '%d' % e.row if cols == 1 else '%d, %d' % (e.row, e.col),
                    'statement': printer.statement(e.expr, hoist)} for e in out_plan.entries]
        outputs.append({'name': out.name, 'guard': 'want_%s' % out.name, 'scalar': out.scalar,
                        'local': '_%s' % out.name, 'type': _matrix_type(rows, cols),
                        'set_zero': len(out_plan.entries) < rows * cols, 'entries': entries})
    return outputs


def _component_tables(model, spec):
    """(aliases, tables): outputs whose components are a model vector get a namespace
    alias to it; other named components get their own index enum and table."""
    vectors = {id(variables): name for name, variables in model.vectors}
    aliases, tables = [], []
    for out in spec.outputs:
        if not out.components:
            continue
        if id(out.components) in vectors:
            aliases.append((out.name, '::heli::gen::%s::%s' % (model.name, vectors[id(out.components)])))
        else:
            tables.append((out.name, out.components))
    return aliases, tables


def function_context(model, spec, plan, instantiate=True, hoist=True):
    """Everything function.h.j2 and function.cc.j2 place, as strings (`hoist`: see
    ScalarCxxPrinter.statement)."""
    printer = ScalarCxxPrinter(_symbol_names(spec), part_limit=PART_LIMIT,
                               keep_product_order=spec.keep_product_order)
    aliases, tables = _component_tables(model, spec)
    header = header_path(model, spec)
    instantiation = None
    if instantiate:
        instantiation = {
            'source': header[:-2] + '.cc',
            'declaration': '%s %s<double>(%s)' % (_return_type(spec, 'double'), spec.name,
                                                 ', '.join(_parameters(spec, 'double', False)))}
    return {
        'name': spec.name, 'snake_name': snake_case(spec.name), 'header': header,
        'doc': _doc(spec, plan), 'return_type': _return_type(spec), 'params': _parameters(spec),
        'return_value': spec.return_value, 'total_ops': plan.total_ops,
        'temporaries': plan.temporaries, 'unused': plan.unused_arguments,
        'blocks': _printed_blocks(spec, plan, printer, hoist),
        'outputs': _printed_outputs(spec, plan, printer, hoist),
        'aliases': aliases, 'tables': tables, 'instantiation': instantiation,
    }


def _used_functions(context):
    """The math functions the printed body calls (each gets a using-declaration)."""
    texts = []
    for block in context['blocks']:
        texts += [t['statement'] for t in block['terms']]
    for out in context['outputs']:
        texts += [e['statement'] for e in out['entries']]
    body = '\n'.join(s.text + '\n' + '\n'.join(text for _, text in s.prelude) for s in texts)
    return [f for f in MATH_FUNCTIONS if re.search(r'\b%s\(' % f, body)]


def function_header(model, context):
    return render('function.h.j2', model=model, fn=context, math_functions=_used_functions(context))


def function_source(model, context):
    return render('function.cc.j2', model=model, fn=context)


def model_info(model, function_entries):
    return render('model_info.h.j2', model=model, functions=function_entries)


def common_types():
    return render('model_info_types.h.j2')


def sources_list(sources):
    return render('sources.cmake.j2', sources=sources)
