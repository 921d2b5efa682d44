"""sessions trials steps responses predictions

Revision ID: 0001
Revises: 
Create Date: 2026-12-13 04:22:59.824186
"""
from alembic import op
import sqlalchemy as sa


revision = '0001'
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    
    op.create_table('config_snapshots',
    sa.Column('hash', sa.String(length=64), nullable=False),
    sa.Column('study_id', sa.String(length=100), nullable=False),
    sa.Column('config', sa.JSON(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('hash')
    )
    with op.batch_alter_table('config_snapshots', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_config_snapshots_study_id'), ['study_id'], unique=False)

    op.create_table('entry_log',
    sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
    sa.Column('study_id', sa.String(length=100), nullable=False),
    sa.Column('worker_id', sa.String(length=200), nullable=True),
    sa.Column('outcome', sa.String(length=50), nullable=False),
    sa.Column('session_id', sa.String(length=36), nullable=True),
    sa.Column('params', sa.JSON(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('id')
    )
    with op.batch_alter_table('entry_log', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_entry_log_study_id'), ['study_id'], unique=False)

    op.create_table('sessions',
    sa.Column('id', sa.String(length=36), nullable=False),
    sa.Column('study_id', sa.String(length=100), nullable=False),
    sa.Column('study_group', sa.String(length=100), nullable=False),
    sa.Column('participant_id', sa.String(length=200), nullable=False),
    sa.Column('worker_id', sa.String(length=200), nullable=True),
    sa.Column('platform', sa.String(length=20), nullable=False),
    sa.Column('resume_token', sa.String(length=64), nullable=False),
    sa.Column('cell', sa.String(length=300), nullable=False),
    sa.Column('pages', sa.JSON(), nullable=False),
    sa.Column('page_index', sa.Integer(), nullable=False),
    sa.Column('last_seen_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('config_hash', sa.String(length=64), nullable=False),
    sa.Column('simulated', sa.Boolean(), nullable=False),
    sa.Column('condition_order', sa.JSON(), nullable=False),
    sa.Column('seed', sa.BigInteger(), nullable=False),
    sa.Column('current_trial', sa.Integer(), nullable=False),
    sa.Column('status', sa.String(length=20), nullable=False),
    sa.Column('completion_code', sa.String(length=32), nullable=False),
    sa.Column('entry_params', sa.JSON(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('finished_at', sa.DateTime(timezone=True), nullable=True),
    sa.ForeignKeyConstraint(['config_hash'], ['config_snapshots.hash'], ),
    sa.PrimaryKeyConstraint('id'),
    sa.UniqueConstraint('resume_token')
    )
    with op.batch_alter_table('sessions', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_sessions_cell'), ['cell'], unique=False)
        batch_op.create_index(batch_op.f('ix_sessions_study_group'), ['study_group'], unique=False)
        batch_op.create_index(batch_op.f('ix_sessions_study_id'), ['study_id'], unique=False)
        batch_op.create_index(batch_op.f('ix_sessions_worker_id'), ['worker_id'], unique=False)

    op.create_table('predictions',
    sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
    sa.Column('session_id', sa.String(length=36), nullable=False),
    sa.Column('trial_index', sa.Integer(), nullable=False),
    sa.Column('step_index', sa.Integer(), nullable=False),
    sa.Column('robot_move', sa.Integer(), nullable=False),
    sa.Column('goal', sa.String(length=100), nullable=False),
    sa.Column('confidence', sa.Integer(), nullable=False),
    sa.Column('correct', sa.Boolean(), nullable=False),
    sa.Column('t_ms', sa.BigInteger(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['session_id'], ['sessions.id'], ),
    sa.PrimaryKeyConstraint('id'),
    sa.UniqueConstraint('session_id', 'trial_index', 'step_index')
    )
    with op.batch_alter_table('predictions', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_predictions_session_id'), ['session_id'], unique=False)

    op.create_table('responses',
    sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
    sa.Column('session_id', sa.String(length=36), nullable=False),
    sa.Column('page_index', sa.Integer(), nullable=False),
    sa.Column('page', sa.String(length=50), nullable=False),
    sa.Column('condition', sa.String(length=100), nullable=True),
    sa.Column('item_id', sa.String(length=100), nullable=False),
    sa.Column('value', sa.Integer(), nullable=True),
    sa.Column('text', sa.String(length=5000), nullable=True),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['session_id'], ['sessions.id'], ),
    sa.PrimaryKeyConstraint('id'),
    sa.UniqueConstraint('session_id', 'page_index', 'item_id')
    )
    with op.batch_alter_table('responses', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_responses_session_id'), ['session_id'], unique=False)

    op.create_table('steps',
    sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
    sa.Column('session_id', sa.String(length=36), nullable=False),
    sa.Column('trial_index', sa.Integer(), nullable=False),
    sa.Column('step_index', sa.Integer(), nullable=False),
    sa.Column('actor', sa.String(length=10), nullable=False),
    sa.Column('state_before', sa.JSON(), nullable=False),
    sa.Column('action', sa.String(length=50), nullable=False),
    sa.Column('state_after', sa.JSON(), nullable=False),
    sa.Column('reward', sa.Float(), nullable=False),
    sa.Column('t_ms', sa.BigInteger(), nullable=False),
    sa.Column('decision', sa.JSON(), nullable=True),
    sa.Column('details', sa.JSON(), nullable=True),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['session_id'], ['sessions.id'], ),
    sa.PrimaryKeyConstraint('id'),
    sa.UniqueConstraint('session_id', 'trial_index', 'step_index', 'actor')
    )
    with op.batch_alter_table('steps', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_steps_session_id'), ['session_id'], unique=False)

    op.create_table('trials',
    sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
    sa.Column('session_id', sa.String(length=36), nullable=False),
    sa.Column('trial_index', sa.Integer(), nullable=False),
    sa.Column('condition', sa.String(length=100), nullable=False),
    sa.Column('goal', sa.String(length=100), nullable=False),
    sa.Column('practice', sa.Boolean(), nullable=False),
    sa.Column('status', sa.String(length=20), nullable=False),
    sa.Column('task_state', sa.JSON(), nullable=True),
    sa.Column('belief', sa.JSON(), nullable=True),
    sa.Column('next_step', sa.Integer(), nullable=False),
    sa.Column('started_ms', sa.BigInteger(), nullable=True),
    sa.Column('started_at', sa.DateTime(timezone=True), nullable=True),
    sa.Column('ended_at', sa.DateTime(timezone=True), nullable=True),
    sa.Column('reward', sa.Float(), nullable=True),
    sa.Column('path_length', sa.Integer(), nullable=True),
    sa.Column('human_moves', sa.Integer(), nullable=True),
    sa.Column('robot_moves', sa.Integer(), nullable=True),
    sa.Column('counter_moves', sa.Integer(), nullable=True),
    sa.Column('task_time_ms', sa.BigInteger(), nullable=True),
    sa.Column('exhaustion', sa.Float(), nullable=True),
    sa.Column('restarts', sa.Integer(), nullable=True),
    sa.ForeignKeyConstraint(['session_id'], ['sessions.id'], ),
    sa.PrimaryKeyConstraint('id'),
    sa.UniqueConstraint('session_id', 'trial_index')
    )
    with op.batch_alter_table('trials', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_trials_session_id'), ['session_id'], unique=False)

    


def downgrade() -> None:
    
    with op.batch_alter_table('trials', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_trials_session_id'))

    op.drop_table('trials')
    with op.batch_alter_table('steps', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_steps_session_id'))

    op.drop_table('steps')
    with op.batch_alter_table('responses', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_responses_session_id'))

    op.drop_table('responses')
    with op.batch_alter_table('predictions', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_predictions_session_id'))

    op.drop_table('predictions')
    with op.batch_alter_table('sessions', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_sessions_worker_id'))
        batch_op.drop_index(batch_op.f('ix_sessions_study_id'))
        batch_op.drop_index(batch_op.f('ix_sessions_study_group'))
        batch_op.drop_index(batch_op.f('ix_sessions_cell'))

    op.drop_table('sessions')
    with op.batch_alter_table('entry_log', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_entry_log_study_id'))

    op.drop_table('entry_log')
    with op.batch_alter_table('config_snapshots', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_config_snapshots_study_id'))

    op.drop_table('config_snapshots')
    
