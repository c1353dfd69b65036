//! Memory: `mem-used`, `mem-requests`, `release-mem`, as the host's allocator reports them
//! (see `clipsx_runtime::memory`).

use clipsx_lang::Arity;
use clipsx_runtime::memory;
use clipsx_runtime::{Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict("mem-used", Arity::exactly(0), |_, _| {
        Ok(Value::Integer(memory::in_use().0 as i64))
    })
    .doc("the bytes of memory in use: the allocator's live blocks (the process's resident memory when the host's allocator cannot tell)")
    .returns(Types::INTEGER);
    r.strict("mem-requests", Arity::exactly(0), |_, _| {
        Ok(match memory::in_use().1 {
            Some(n) => Value::Integer(n as i64),
            None => Value::boolean(false),
        })
    })
    .doc("the number of memory blocks in use (FALSE when the host's allocator cannot tell)");
    r.strict("release-mem", Arity::exactly(0), |e, _| {
        e.release_spare_memory();
        Ok(Value::Integer(memory::release() as i64))
    })
    .doc("the bytes of free memory given back to the operating system")
    .returns(Types::INTEGER);
}
