//! Specialisation constants set in the SPIR-V itself, before naga reads it.
//!
//! The ash backend hands its pipelines' constants (variant.glsl, output.glsl) to the driver
//! as `VkSpecializationInfo`, and the driver compiles each pipeline with the branches it
//! cannot take removed. wgpu takes SPIR-V through naga, whose reader accepts a plain
//! `OpSpecConstant` but not the `OpSpecConstantOp` that glslang emits for an expression of
//! constants (`VARIANT_LIGHT_COUNT == 0u`). So the wgpu backend does the driver's part here:
//! every specialisation constant becomes a plain constant with the pipeline's value, and
//! every expression of them the constant it evaluates to. Both backends then run the same
//! specialised shader; without this the wgpu builds kept every run-time switch, which
//! llvmpipe pays for at every pixel (it runs both sides of a branch under a mask).

use spirv::{Decoration, Op};
use std::collections::HashMap;

/// A constant's value: 32-bit integers and booleans are all the shaders' constants use.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Value {
    Bool(bool),
    Int(u32),
}

/// The words of one instruction: its opcode and operands.
struct Inst<'a> {
    op: u32,
    operands: &'a [u32],
}

/// The instructions of a module (after its 5-word header), or the first malformed one.
fn instructions(words: &[u32]) -> Result<Vec<Inst<'_>>, String> {
    let mut out = vec![];
    let mut at = 5;
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        if count == 0 || at + count > words.len() {
            return Err(format!("a malformed instruction at word {at}"));
        }
        out.push(Inst {
            op: words[at] & 0xffff,
            operands: &words[at + 1..at + count],
        });
        at += count;
    }
    Ok(out)
}

/// Appends an instruction: its word count and opcode, then its operands.
fn emit(out: &mut Vec<u32>, opcode: u32, operands: &[u32]) {
    out.push(((operands.len() as u32 + 1) << 16) | opcode);
    out.extend_from_slice(operands);
}

fn push(out: &mut Vec<u32>, op: Op, operands: &[u32]) {
    emit(out, op as u32, operands);
}

/// Whether `spirv` has any specialisation constant (a module without them needs one build).
pub fn has_constants(spirv: &[u32]) -> bool {
    instructions(spirv).is_ok_and(|all| {
        all.iter().any(|i| {
            i.op == Op::Decorate as u32 && i.operands.get(1) == Some(&(Decoration::SpecId as u32))
        })
    })
}

/// `spirv` with specialisation constant `id` set to `values[id]` (an id past the end keeps
/// its default), as `VkSpecializationInfo` would set it: a bool is true when its value is
/// not 0.
pub fn specialize(spirv: &[u32], values: &[u32]) -> Result<Vec<u32>, String> {
    if spirv.len() < 5 {
        return Err("shorter than a SPIR-V header".into());
    }
    let all = instructions(spirv)?;
    let is = |i: &Inst, op: Op| i.op == op as u32;
    // The constant ids of the decorated results.
    let spec_id: HashMap<u32, u32> = all
        .iter()
        .filter(|i| is(i, Op::Decorate) && i.operands.get(1) == Some(&(Decoration::SpecId as u32)))
        .filter_map(|i| Some((i.operands[0], *i.operands.get(2)?)))
        .collect();
    let value_of = |result: u32| spec_id.get(&result).and_then(|&id| values.get(id as usize));
    // Result ids of the 32-bit integer and the bool types, then of the known constants.
    let mut int32 = vec![];
    let mut bool_type = vec![];
    let mut known: HashMap<u32, Value> = HashMap::new();
    let mut out = spirv[..5].to_vec();
    for i in &all {
        let o = i.operands;
        let op = Op::from_u32(i.op);
        match op {
            Some(Op::Decorate)
                if spec_id.contains_key(&o[0]) && o[1] == Decoration::SpecId as u32 =>
            {
                continue
            }
            Some(Op::TypeInt) if o.get(1) == Some(&32) => int32.push(o[0]),
            Some(Op::TypeBool) => bool_type.push(o[0]),
            Some(Op::Constant) if int32.contains(&o[0]) => {
                known.insert(o[1], Value::Int(o[2]));
            }
            Some(Op::ConstantTrue) => {
                known.insert(o[1], Value::Bool(true));
            }
            Some(Op::ConstantFalse) => {
                known.insert(o[1], Value::Bool(false));
            }
            Some(Op::SpecConstantTrue | Op::SpecConstantFalse) => {
                let default = op == Some(Op::SpecConstantTrue);
                let set = value_of(o[1]).map_or(default, |&v| v != 0);
                known.insert(o[1], Value::Bool(set));
                push(&mut out, constant_op(Value::Bool(set)), &o[..2]);
                continue;
            }
            Some(Op::SpecConstant) => {
                let mut words = o.to_vec();
                if int32.contains(&o[0]) {
                    if let Some(&v) = value_of(o[1]) {
                        words[2] = v;
                    }
                    known.insert(o[1], Value::Int(words[2]));
                } else if value_of(o[1]).is_some() {
                    return Err(format!("constant %{} is not a 32-bit integer", o[1]));
                }
                push(&mut out, Op::Constant, &words);
                continue;
            }
            Some(Op::SpecConstantComposite) => {
                push(&mut out, Op::ConstantComposite, o);
                continue;
            }
            Some(Op::SpecConstantOp) => {
                let (ty, result) = (o[0], o[1]);
                let args = o[3..]
                    .iter()
                    .map(|a| {
                        known
                            .get(a)
                            .copied()
                            .ok_or(format!("%{a} is not a known constant"))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let v = evaluate(o[2], &args)
                    .map_err(|e| format!("OpSpecConstantOp %{result}: {e}"))?;
                match v {
                    Value::Bool(_) if bool_type.contains(&ty) => {}
                    Value::Int(_) if int32.contains(&ty) => {}
                    _ => {
                        return Err(format!(
                            "OpSpecConstantOp %{result}: its type is not {v:?}'s"
                        ))
                    }
                }
                known.insert(result, v);
                match v {
                    Value::Int(n) => push(&mut out, Op::Constant, &[ty, result, n]),
                    Value::Bool(_) => push(&mut out, constant_op(v), &[ty, result]),
                }
                continue;
            }
            _ => {}
        }
        emit(&mut out, i.op, i.operands);
    }
    Ok(out)
}

fn constant_op(v: Value) -> Op {
    match v {
        Value::Bool(true) => Op::ConstantTrue,
        Value::Bool(false) => Op::ConstantFalse,
        Value::Int(_) => Op::Constant,
    }
}

/// The value of operation `opcode` (SPIR-V's opcode numbers) on constant `args`: the
/// operations the SPIR-V specification allows in OpSpecConstantOp on scalars.
fn evaluate(opcode: u32, args: &[Value]) -> Result<Value, String> {
    use Value::{Bool, Int};
    let op = Op::from_u32(opcode).ok_or(format!("unknown opcode {opcode}"))?;
    let signed = |v: u32| v as i32;
    Ok(match (op, args) {
        (Op::Select, &[Bool(c), a, b]) => match c {
            true => a,
            false => b,
        },
        (Op::SConvert | Op::UConvert, &[Int(a)]) => Int(a),
        (Op::SNegate, &[Int(a)]) => Int(a.wrapping_neg()),
        (Op::Not, &[Int(a)]) => Int(!a),
        (Op::LogicalNot, &[Bool(a)]) => Bool(!a),
        (_, &[Bool(a), Bool(b)]) => Bool(match op {
            Op::LogicalAnd => a && b,
            Op::LogicalOr => a || b,
            Op::LogicalEqual => a == b,
            Op::LogicalNotEqual => a != b,
            _ => return Err(format!("{op:?} on booleans")),
        }),
        (_, &[Int(a), Int(b)]) => {
            let nonzero = |b: u32| match b {
                0 => Err(format!("{op:?} by zero")),
                _ => Ok(b),
            };
            match op {
                Op::IAdd => Int(a.wrapping_add(b)),
                Op::ISub => Int(a.wrapping_sub(b)),
                Op::IMul => Int(a.wrapping_mul(b)),
                Op::UDiv => Int(a / nonzero(b)?),
                Op::UMod => Int(a % nonzero(b)?),
                Op::SDiv => Int(signed(a).wrapping_div(signed(nonzero(b)?)) as u32),
                Op::SRem => Int(signed(a).wrapping_rem(signed(nonzero(b)?)) as u32),
                Op::ShiftLeftLogical => Int(a.wrapping_shl(b)),
                Op::ShiftRightLogical => Int(a.wrapping_shr(b)),
                Op::ShiftRightArithmetic => Int(signed(a).wrapping_shr(b) as u32),
                Op::BitwiseOr => Int(a | b),
                Op::BitwiseXor => Int(a ^ b),
                Op::BitwiseAnd => Int(a & b),
                Op::IEqual => Bool(a == b),
                Op::INotEqual => Bool(a != b),
                Op::UGreaterThan => Bool(a > b),
                Op::UGreaterThanEqual => Bool(a >= b),
                Op::ULessThan => Bool(a < b),
                Op::ULessThanEqual => Bool(a <= b),
                Op::SGreaterThan => Bool(signed(a) > signed(b)),
                Op::SGreaterThanEqual => Bool(signed(a) >= signed(b)),
                Op::SLessThan => Bool(signed(a) < signed(b)),
                Op::SLessThanEqual => Bool(signed(a) <= signed(b)),
                _ => return Err(format!("{op:?} on integers")),
            }
        }
        _ => return Err(format!("{op:?} on {args:?}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A module with `uint K = 5` (constant id 0), `bool B = true` (id 1), and
    /// `K == 0u` (%5), `K & 4u` (%6), `B && (K == 0u)` (%7), `B ? K : 0u` (%8).
    fn module() -> Vec<u32> {
        let mut w = vec![0x0723_0203, 0x0001_0000, 0, 20, 0];
        push(&mut w, Op::Decorate, &[3, Decoration::SpecId as u32, 0]);
        push(&mut w, Op::Decorate, &[4, Decoration::SpecId as u32, 1]);
        push(&mut w, Op::TypeInt, &[1, 32, 0]);
        push(&mut w, Op::TypeBool, &[2]);
        push(&mut w, Op::SpecConstant, &[1, 3, 5]);
        push(&mut w, Op::SpecConstantTrue, &[2, 4]);
        push(&mut w, Op::Constant, &[1, 9, 0]);
        push(&mut w, Op::Constant, &[1, 10, 4]);
        push(&mut w, Op::SpecConstantOp, &[2, 5, Op::IEqual as u32, 3, 9]);
        push(
            &mut w,
            Op::SpecConstantOp,
            &[1, 6, Op::BitwiseAnd as u32, 3, 10],
        );
        push(
            &mut w,
            Op::SpecConstantOp,
            &[2, 7, Op::LogicalAnd as u32, 4, 5],
        );
        push(
            &mut w,
            Op::SpecConstantOp,
            &[1, 8, Op::Select as u32, 4, 3, 9],
        );
        w
    }

    /// The constants of a specialised module by result id, and that it has no spec op left.
    fn constants(words: &[u32]) -> HashMap<u32, Value> {
        let mut c = HashMap::new();
        for i in instructions(words).unwrap() {
            let o = i.operands;
            match Op::from_u32(i.op).unwrap() {
                Op::Constant => c.insert(o[1], Value::Int(o[2])),
                Op::ConstantTrue => c.insert(o[1], Value::Bool(true)),
                Op::ConstantFalse => c.insert(o[1], Value::Bool(false)),
                Op::Decorate | Op::TypeInt | Op::TypeBool => None,
                other => panic!("{other:?} left in the module"),
            };
        }
        c
    }

    #[test]
    fn defaults_are_kept_when_no_value_is_given() {
        let c = constants(&specialize(&module(), &[]).unwrap());
        assert_eq!(c[&3], Value::Int(5));
        assert_eq!(c[&5], Value::Bool(false));
        assert_eq!(c[&6], Value::Int(4));
        assert_eq!(c[&7], Value::Bool(false));
        assert_eq!(c[&8], Value::Int(5));
    }

    #[test]
    fn values_replace_the_defaults_and_reach_every_expression() {
        let s = specialize(&module(), &[0, 0]).unwrap();
        assert!(has_constants(&module()) && !has_constants(&s));
        let c = constants(&s);
        assert_eq!(c[&3], Value::Int(0));
        assert_eq!(c[&4], Value::Bool(false));
        assert_eq!(c[&5], Value::Bool(true));
        assert_eq!(c[&6], Value::Int(0));
        assert_eq!(c[&7], Value::Bool(false));
        assert_eq!(c[&8], Value::Int(0));
        let c = constants(&specialize(&module(), &[12, 1]).unwrap());
        assert_eq!(
            (c[&6], c[&7], c[&8]),
            (Value::Int(4), Value::Bool(false), Value::Int(12))
        );
    }

    #[test]
    fn an_operation_it_cannot_evaluate_is_an_error() {
        let mut w = module();
        push(&mut w, Op::SpecConstantOp, &[1, 11, Op::UDiv as u32, 3, 9]);
        let e = specialize(&w, &[]).unwrap_err();
        assert!(e.contains("%11") && e.contains("by zero"), "{e}");
        let mut w = module();
        push(&mut w, Op::SpecConstantOp, &[1, 12, Op::FAdd as u32, 3, 3]);
        assert!(specialize(&w, &[]).unwrap_err().contains("FAdd"));
        assert!(specialize(&[0x0723_0203, 0, 0, 0, 0, 0xffff_0001], &[]).is_err());
    }
}
