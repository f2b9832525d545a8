"""Generated files and manifest entries from ModelSpecs: plan, print, render.

Output style follows SymForce's generated code: one header per function, templated on
`Scalar`, fixed-size Eigen arguments, optional output pointers, a banner that says how
to regenerate, and the operation count after common-subexpression elimination (CSE).
A function of INSTANTIATE_MIN_OPS operations or more also gets a translation unit that
instantiates it for double, compiled once into heli_generated; its header declares that
instantiation `extern`, so that the users of the double version do not compile it again.
(A smaller function costs less to instantiate where it is used than a translation unit
of its own, which parses Eigen again: about 2.5 s each.)

One step further than SymForce: every intermediate term is tagged with the set of
outputs that need it, and terms that not every output needs are evaluated only when
one of their outputs is requested (plan.py).
"""

from . import render
from .plan import plan_function


INSTANTIATE_MIN_OPS = 400


def generate_function(model, spec):
    """Returns ({relative path: text}, manifest entry) for one FunctionSpec."""
    plan = plan_function(spec)
    instantiate = plan.total_ops >= INSTANTIATE_MIN_OPS
    context = render.function_context(model, spec, plan, instantiate=instantiate)
    files = {context['header']: render.function_header(model, context)}
    entry = {'name': spec.name, 'header': context['header']}
    if instantiate:
        files[context['instantiation']['source']] = render.function_source(model, context)
        entry['source'] = context['instantiation']['source']
    entry.update({
        'cse': spec.use_cse,
        'ops': plan.total_ops,
        'temporaries': plan.temporaries,
        'outputs': [_output_entry(out, out_plan) for out, out_plan in zip(spec.outputs, plan.outputs)],
    })
    return files, entry


def _output_entry(out, out_plan):
    entry = {'name': out.name, 'rows': out.shape[0], 'cols': out.shape[1],
             'nonzeros': len(out_plan.entries), 'ops': out_plan.ops}
    if out.components:
        entry['components'] = [{'name': v.name, 'unit': v.unit} for v in out.components]
    return entry


def generate_model_info(model, function_entries):
    """Header with the model's variables, parameters, constants and function op counts."""
    return render.model_info(model, function_entries)


def model_entry(model, function_entries):
    """The manifest entry of a model."""
    entry = {'name': model.name, 'source': model.source, 'description': model.description,
             'functions': function_entries}
    if model.integer_constants:
        entry['integer_constants'] = {c.name: (list(c.value) if isinstance(c.value, (list, tuple))
                                               else c.value) for c in model.integer_constants}
    return entry


def generate_common_types():
    return render.common_types()


def generate_sources_list(sources):
    """generated/sources.cmake: the translation units of heli_generated."""
    return render.sources_list(sorted(sources))
