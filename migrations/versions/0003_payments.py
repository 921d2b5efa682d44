"""payments: every approval, rejection and bonus sent to MTurk or Prolific, with its time

Revision ID: 0003_payments
Revises: 0002
Create Date: 2026-12-17 01:40:00
"""
from alembic import op
import sqlalchemy as sa


revision = '0003_payments'
down_revision = '0002'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'payments',
        sa.Column('id', sa.Integer(), autoincrement=True, nullable=False),
        sa.Column('token', sa.String(length=64), nullable=False),
        sa.Column('study_id', sa.String(length=100), nullable=False),
        sa.Column('session_id', sa.String(length=36), nullable=True),
        sa.Column('platform', sa.String(length=20), nullable=False),
        sa.Column('sandbox', sa.Boolean(), nullable=False),
        sa.Column('action', sa.String(length=20), nullable=False),
        sa.Column('worker_id', sa.String(length=200), nullable=False),
        sa.Column('assignment_id', sa.String(length=200), nullable=False),
        sa.Column('amount', sa.String(length=20), nullable=True),
        sa.Column('reason', sa.String(length=1100), nullable=False),
        sa.Column('status', sa.String(length=20), nullable=False),
        sa.Column('external_id', sa.String(length=100), nullable=True),
        sa.Column('message', sa.String(length=1000), nullable=True),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
        sa.PrimaryKeyConstraint('id'),
        sa.UniqueConstraint('token'),
    )
    op.create_index('ix_payments_study_id', 'payments', ['study_id'])
    op.create_index('ix_payments_session_id', 'payments', ['session_id'])


def downgrade() -> None:
    op.drop_index('ix_payments_session_id', table_name='payments')
    op.drop_index('ix_payments_study_id', table_name='payments')
    op.drop_table('payments')
